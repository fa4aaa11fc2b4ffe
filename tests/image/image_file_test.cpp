// image/image_file.h: files written and read back, checked through OpenImageIO directly; the
// module that holds the image layer's OpenImageIO use, loaded on first use and found where
// image_file.h says.
#include "image/image_file.h"
#include "image/image_io_module.h"
#include "image/raster.h"
#include "tests/support/run_command.h"
#include "tests/support/temp_dir.h"

#include <OpenImageIO/imageio.h>
#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace {

std::vector<std::string> sorted(std::vector<std::string> names) {
    std::sort(names.begin(), names.end());
    return names;
}

image::AovImage gradient(int w, int h) {
    image::AovImage img(w, h, true);
    for (size_t i = 0; i < img.pixels(); ++i) {
        img.rgb[3 * i] = float(i % w) / float(w - 1);
        img.rgb[3 * i + 1] = float(i / w) / float(h - 1);
        img.rgb[3 * i + 2] = 0.25f;
        img.z[i] = 1.0f + 1e-3f * float(i);
        img.normal[3 * i + 1] = 1.0f;
        img.mask[i] = float(i % 2);
        img.steps[i] = float(i % 17);
        img.id[i] = float(int(i % 3) - 1);
    }
    return img;
}

} // namespace

TEST_CASE("EXR round trip keeps every channel exactly, Z in the channel named Z", "[image]") {
    test::TempDir dir;
    const image::AovImage img = gradient(13, 7);
    const std::string path = dir.file("a.exr");
    image::write_image(img, path, {{"marchlab:command", "unit test"}});

    const image::AovImage back = image::read_image(path);
    CHECK(back.width == 13);
    CHECK(back.height == 7);
    CHECK(back.rgb == img.rgb);
    CHECK(back.z == img.z);
    CHECK(back.normal == img.normal);
    CHECK(back.mask == img.mask);
    CHECK(back.steps == img.steps);
    CHECK(back.id == img.id);

    auto in = OIIO::ImageInput::open(path);
    REQUIRE(in);
    const std::vector<std::string> all = {"R",   "G",   "B",    "Z",     "N.X",
                                          "N.Y", "N.Z", "mask", "steps", "id"};
    CHECK(sorted(in->spec().channelnames) == sorted(all)); // OpenEXR orders them as it likes
    CHECK(in->spec().z_channel == 3);
    CHECK(in->spec().get_string_attribute("marchlab:command") == "unit test");
    CHECK(in->spec().format == OIIO::TypeDesc::FLOAT);
    CHECK(in->spec().channelformats.empty()); // every channel in `format`
    CHECK(in->spec().get_string_attribute("compression") == "zip");
}

TEST_CASE("PNG holds the colour quantised to 8 bits", "[image]") {
    test::TempDir dir;
    image::AovImage img = gradient(11, 5);
    img.rgb[0] = 1.7f; // out of range: clamped
    const std::string path = dir.file("c.png");
    image::write_image(img, path);
    const image::AovImage back = image::read_image(path);
    CHECK_FALSE(back.has_aovs());
    for (size_t i = 0; i < back.rgb.size(); ++i) {
        CAPTURE(i);
        CHECK(std::abs(back.rgb[i] - std::min(img.rgb[i], 1.0f)) <= 0.5f / 255.0f + 1e-6f);
    }
}

TEST_CASE("writes are atomic: no temporary files remain, failures keep the old file", "[image]") {
    // Atomic means written beside the target and renamed over it (image_file.h): a successful
    // overwrite leaves a new inode at the path (a writer that truncated and rewrote the old
    // file in place would keep its inode), and a refused write leaves the old file's inode and
    // bytes as they were.
    test::TempDir dir;
    const std::string path = dir.file("keep.exr");
    {
        std::ofstream old(path);
        old << "previous contents";
    }
    const auto inode = [&] {
        struct stat st {};
        REQUIRE(::stat(path.c_str(), &st) == 0);
        return st.st_ino;
    };
    const auto bytes = [&] {
        std::ifstream in(path, std::ios::binary);
        return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    };
    // The old file stays open, so its inode cannot be freed and reused by the new one.
    std::ifstream held(path, std::ios::binary);
    const auto first = inode();

    // An EXR without AOVs is refused before anything is written.
    const image::AovImage colour_only(4, 4, false);
    CHECK_THROWS_AS(image::write_image(colour_only, path), image::ImageError);
    CHECK(bytes() == "previous contents");
    CHECK(inode() == first);

    image::write_image(gradient(4, 4), path);
    const auto second = inode();
    CHECK(second != first); // renamed into place
    CHECK(image::read_image(path).rgb == gradient(4, 4).rgb);
    const std::string written = bytes();

    // A NaN is refused (write_image checks every value): the file written above stays.
    image::AovImage bad = gradient(4, 4);
    bad.z[5] = std::nanf("");
    CHECK_THROWS_AS(image::write_image(bad, path), image::ImageError);
    CHECK(inode() == second);
    CHECK(bytes() == written);

    int files = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
        ++files;
        CHECK(e.path().filename() == "keep.exr");
    }
    CHECK(files == 1);
}

TEST_CASE("bad output paths are refused before rendering", "[image]") {
    test::TempDir dir;
    CHECK_THROWS_WITH(image::check_writable(dir.file("x.jpg")),
                      Catch::Matchers::Contains("expected .png or .exr"));
    CHECK_THROWS_WITH(image::check_writable(dir.file("missing/x.png")),
                      Catch::Matchers::Contains("does not exist"));
    CHECK_THROWS_WITH(image::check_writable(dir.path().string() + "/.png"),
                      Catch::Matchers::Contains("expected .png or .exr") ||
                          Catch::Matchers::Contains("directory"));
    CHECK_NOTHROW(image::check_writable(dir.file("ok.EXR")));
}

namespace {

// Half's spacing at |v|: 2^(e - 10) for |v| in [2^e, 2^(e + 1)), 2^-24 below 2^-14 (subnormal).
double half_ulp(double v) {
    int e = 0;
    std::frexp(std::abs(v), &e); // |v| = m 2^e, m in [0.5, 1)
    return std::ldexp(1.0, std::max(e - 1, -14) - 10);
}

// Whether v is a half value: finite in half's range, a whole multiple of half's spacing there.
bool is_half(double v) {
    if (v == 0.0) return true;
    const double q = v / half_ulp(v);
    return std::abs(v) <= 65504.0 && q == std::round(q);
}

std::vector<std::string> channel_names(const std::string& path) {
    auto in = OIIO::ImageInput::open(path);
    REQUIRE(in);
    return in->spec().channelnames;
}

} // namespace

TEST_CASE("EXR channel groups are read by name in any case and listed in the order of image_file.h",
          "[image]") {
    using image::ExrChannels;
    CHECK(image::parse_exr_channels("all") == ExrChannels{});
    CHECK(image::parse_exr_channels("RGB,Z,N,mask,steps,id") == ExrChannels{});
    CHECK(image::parse_exr_channels("id, rgb ,z") ==
          ExrChannels{true, true, false, false, false, true});
    CHECK(image::parse_exr_channels("colour,normal,color,n") ==
          ExrChannels{true, false, true, false, false, false});
    CHECK(image::parse_exr_channels("Mask,STEPS") ==
          ExrChannels{false, false, false, true, true, false});
    CHECK(image::to_string(ExrChannels{}) == "RGB,Z,N,mask,steps,id");
    CHECK(image::to_string(ExrChannels{false, true, false, false, true, true}) == "Z,steps,id");
    for (const char* bad : {"", " ", "RGB,,Z", "rgba", "N.X", "depth"}) {
        CAPTURE(bad);
        CHECK_THROWS_WITH(image::parse_exr_channels(bad),
                          Catch::Matchers::Contains("RGB,Z,N,mask,steps,id, or all"));
    }
}

TEST_CASE("an EXR of chosen channel groups holds those alone and reads back with the others empty",
          "[image]") {
    test::TempDir dir;
    const image::AovImage img = gradient(9, 6);
    const std::string path = dir.file("some.exr");
    image::write_image(img, path, {{"marchlab:command", "subset"}},
                       {.exr_channels = image::parse_exr_channels("id,Z,N")});

    auto in = OIIO::ImageInput::open(path);
    REQUIRE(in);
    CHECK(sorted(in->spec().channelnames) == sorted({"Z", "N.X", "N.Y", "N.Z", "id"}));
    CHECK(in->spec().z_channel == 0);
    CHECK(in->spec().format == OIIO::TypeDesc::FLOAT);
    CHECK(in->spec().get_string_attribute("marchlab:command") == "subset");

    const image::AovImage back = image::read_image(path);
    CHECK(back.width == 9);
    CHECK(back.height == 6);
    CHECK(back.rgb.empty());
    CHECK(back.z == img.z);
    CHECK(back.normal == img.normal);
    CHECK(back.id == img.id);
    CHECK(back.mask.empty());
    CHECK(back.steps.empty());
    CHECK_FALSE(back.has_aovs());
    const image::View v = image::view_of(const_cast<image::AovImage&>(back));
    CHECK((v.rgb == nullptr && v.mask == nullptr && v.steps == nullptr));
    CHECK((v.z != nullptr && v.normal != nullptr && v.id != nullptr));

    // The colour alone needs no AOVs.
    const image::AovImage colour_only = gradient(5, 4);
    image::AovImage plain(5, 4, false);
    plain.rgb = colour_only.rgb;
    const std::string rgb_path = dir.file("rgb.exr");
    image::write_image(plain, rgb_path, {}, {.exr_channels = image::parse_exr_channels("RGB")});
    CHECK(sorted(channel_names(rgb_path)) == sorted({"R", "G", "B"}));
    const image::AovImage rgb_back = image::read_image(rgb_path);
    CHECK(rgb_back.rgb == plain.rgb);
    CHECK_FALSE(rgb_back.has_aovs());
    CHECK(rgb_back.z.empty());
}

TEST_CASE("an EXR needs the planes of the groups it is asked for, and one group at least",
          "[image]") {
    test::TempDir dir;
    const image::AovImage plain(4, 4, false);
    const std::string path = dir.file("x.exr");
    CHECK_THROWS_WITH(image::write_image(plain, path),
                      Catch::Matchers::Contains("an EXR needs the AOVs"));
    CHECK_THROWS_WITH(
        image::write_image(plain, path, {}, {.exr_channels = image::parse_exr_channels("RGB,Z")}),
        Catch::Matchers::Contains("group Z was asked for"));
    CHECK_THROWS_WITH(
        image::write_image(plain, path, {}, {.exr_channels = image::parse_exr_channels("mask,id")}),
        Catch::Matchers::Contains("groups mask,id were asked for"));
    CHECK_THROWS_WITH(
        image::write_image(gradient(4, 4), path, {},
                           {.exr_channels = {false, false, false, false, false, false}}),
        Catch::Matchers::Contains("no EXR channel group chosen"));
    CHECK(std::filesystem::is_empty(dir.path()));
}

TEST_CASE(
    "a half EXR rounds colour and normals to half while Z, mask, steps and id stay exact floats",
    "[image]") {
    test::TempDir dir;
    image::AovImage img = gradient(16, 8);
    // Values across half's range, its subnormals included, and counts and labels that half
    // could not hold (2049 is the first integer it rounds).
    const double colours[] = {0.0,    1e-7,    3e-6,  6.1e-5, 0.1, 1.0 / 3.0, 0.7071, 1.0,
                              2.5e-3, 3.14159, 100.3, 2049.0, 6e4, 65504.0,   -0.25,  -4097.5};
    for (size_t i = 0; i < img.pixels(); ++i) {
        for (int k = 0; k < 3; ++k)
            img.rgb[3 * i + size_t(k)] = float(colours[(i + size_t(k) * 5) % 16]);
        const double a = 0.37 * double(i), b = 0.11 * double(i);
        img.normal[3 * i] = float(std::sin(a) * std::cos(b));
        img.normal[3 * i + 1] = float(std::sin(a) * std::sin(b));
        img.normal[3 * i + 2] = float(std::cos(a));
        img.z[i] = i % 5 == 0 ? 1e10f : 1.0f + 1e-4f * float(i);
        img.steps[i] = float(2049 + i);
        img.id[i] = float(4097 + 2 * int(i));
    }
    const std::string path = dir.file("half.exr");
    image::write_image(img, path, {{"marchlab:command", "half"}},
                       {.exr_channels = {}, .exr_half = true});

    auto in = OIIO::ImageInput::open(path);
    REQUIRE(in);
    const OIIO::ImageSpec& spec = in->spec();
    REQUIRE(spec.nchannels == 10);
    for (int c = 0; c < spec.nchannels; ++c) {
        const std::string& name = spec.channelnames[size_t(c)];
        CAPTURE(name);
        const bool half = name == "R" || name == "G" || name == "B" || name.rfind("N.", 0) == 0;
        CHECK(spec.channelformat(c) == (half ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT));
    }
    CHECK(spec.get_string_attribute("marchlab:command") == "half");

    const image::AovImage back = image::read_image(path);
    CHECK(back.z == img.z);
    CHECK(back.mask == img.mask);
    CHECK(back.steps == img.steps);
    CHECK(back.id == img.id);
    const auto rounded = [](const std::vector<float>& wrote, const std::vector<float>& read) {
        REQUIRE(read.size() == wrote.size());
        for (size_t k = 0; k < wrote.size(); ++k) {
            CAPTURE(k, wrote[k], read[k]);
            CHECK(is_half(read[k]));
            CHECK(std::abs(double(read[k]) - double(wrote[k])) <= 0.5 * half_ulp(wrote[k]));
        }
    };
    rounded(img.rgb, back.rgb);
    rounded(img.normal, back.normal);
    CHECK(back.rgb != img.rgb); // some values did round (1/3, 0.1, 100.3...)

    // Colour beyond half's range is refused, not written as infinity; float takes it.
    img.rgb[7] = 65505.0f;
    const std::string big = dir.file("big.exr");
    CHECK_THROWS_WITH(image::write_image(img, big, {}, {.exr_channels = {}, .exr_half = true}),
                      Catch::Matchers::Contains("channel G of pixel (2, 0) is 65505, beyond "
                                                "half's range (65504); nothing written"));
    CHECK_FALSE(std::filesystem::exists(big));
    image::write_image(img, big, {}, {.exr_channels = {}, .exr_half = false});
    CHECK(image::read_image(big).rgb == img.rgb);
}

TEST_CASE("read_image takes the groups a file has and refuses part of one", "[image]") {
    test::TempDir dir;
    const auto write = [&](const std::string& name, const std::vector<std::string>& channels) {
        const std::string path = dir.file(name);
        OIIO::ImageSpec spec(3, 2, int(channels.size()), OIIO::TypeDesc::FLOAT);
        spec.channelnames = channels;
        std::vector<float> px(6 * channels.size());
        for (size_t k = 0; k < px.size(); ++k) px[k] = float(k);
        auto out = OIIO::ImageOutput::create(path);
        REQUIRE(out);
        REQUIRE(out->open(path, spec));
        REQUIRE(out->write_image(OIIO::TypeDesc::FLOAT, px.data()));
        REQUIRE(out->close());
        return path;
    };
    // Another program's order and extra channels: taken by name, extras ignored.
    const image::AovImage a = image::read_image(write("a.exr", {"steps", "A", "B", "G", "R"}));
    CHECK(a.rgb ==
          std::vector<float>{4, 3, 2, 9, 8, 7, 14, 13, 12, 19, 18, 17, 24, 23, 22, 29, 28, 27});
    CHECK(a.steps == std::vector<float>{0, 5, 10, 15, 20, 25});
    CHECK(a.z.empty());

    CHECK_THROWS_WITH(image::read_image(write("b.exr", {"R", "G", "B", "N.X", "N.Z"})),
                      Catch::Matchers::Contains("part of the channel group N only (no N.Y)"));
    CHECK_THROWS_WITH(image::read_image(write("c.exr", {"Y", "A"})),
                      Catch::Matchers::Contains("neither colour (R, G, B) nor any"));
    CHECK_THROWS_WITH(image::read_image(dir.file("missing.exr")),
                      Catch::Matchers::Contains("missing.exr: cannot open"));
}

TEST_CASE("read_channels gives named channels of any file as planes", "[image]") {
    test::TempDir dir;
    const std::string path = dir.file("layers.exr");
    const std::vector<std::string> names = {"ViewLayer.Combined.R", "ViewLayer.Depth.Z",
                                            "ViewLayer.IndexOB.X"};
    OIIO::ImageSpec spec(4, 3, 3, OIIO::TypeDesc::FLOAT);
    spec.channelnames = names;
    std::vector<float> px(36);
    for (size_t k = 0; k < px.size(); ++k) px[k] = 0.5f * float(k);
    auto out = OIIO::ImageOutput::create(path);
    REQUIRE(out);
    REQUIRE(out->open(path, spec));
    REQUIRE(out->write_image(OIIO::TypeDesc::FLOAT, px.data()));
    REQUIRE(out->close());

    const image::Channels c =
        image::read_channels(path, {"ViewLayer.IndexOB.X", "ViewLayer.Combined.R"});
    CHECK(c.width == 4);
    CHECK(c.height == 3);
    REQUIRE(c.planes.size() == 2);
    for (size_t i = 0; i < 12; ++i) {
        CAPTURE(i);
        CHECK(c.planes[0][i] == px[3 * i + 2]);
        CHECK(c.planes[1][i] == px[3 * i]);
    }
    CHECK_THROWS_WITH(image::read_channels(path, {"ViewLayer.Normal.X"}),
                      Catch::Matchers::Contains("has no channel ViewLayer.Normal.X"));
}

// ---- raster.h: OpenImageIO's operations through the module ---------------------------------

TEST_CASE("compare_images gives OpenImageIO's error statistics, PSNR and failure counts",
          "[image]") {
    const image::Raster a(2, 2, 3, std::vector<float>(12, 0.5f));
    image::Raster b = a;
    const image::Difference same = image::compare_images(a, b, 0.01f, 0.01f);
    CHECK(same.failures == 0);
    CHECK(same.max_error == 0.0);
    CHECK(std::isinf(same.psnr));

    b.at(1, 0)[2] = 0.6f;   // one value of one pixel 0.1 off
    b.at(0, 1)[0] = 0.505f; // and one 0.005 off: a warning, not a failure
    const image::Difference d = image::compare_images(a, b, 0.05f, 0.001f);
    CHECK(d.failures == 1);
    CHECK(d.warnings == 2);
    CHECK(d.max_error == Approx(0.1).epsilon(1e-6));
    CHECK(d.max_x == 1);
    CHECK(d.max_y == 0);
    CHECK(d.max_channel == 2);
    CHECK(d.mean_error == Approx(0.105 / 12).epsilon(1e-5));
    // PSNR over values in [0, 1]: 20 log10(1 / rms error).
    CHECK(d.psnr == Approx(20.0 * std::log10(1.0 / d.rms_error)).epsilon(1e-6));

    CHECK_THROWS_WITH(image::compare_images(a, image::Raster(2, 3, 3), 1.0f, 1.0f),
                      Catch::Matchers::Contains("images differ in size"));
}

TEST_CASE("absolute_difference, divide and multiply work value by value, 0 where b is 0",
          "[image]") {
    const image::Raster a(3, 1, 1, std::vector<float>{1.0f, 4.0f, 2.0f});
    const image::Raster b(3, 1, 1, std::vector<float>{3.0f, 2.0f, 0.0f});
    CHECK(image::absolute_difference(a, b).values == std::vector<float>{2.0f, 2.0f, 2.0f});
    CHECK(image::divide(a, b).values == std::vector<float>{1.0f / 3.0f, 2.0f, 0.0f});
    const image::Raster m = image::multiply(a, 0.5f);
    CHECK(m.width == 3);
    CHECK(m.height == 1);
    CHECK(m.channels == 1);
    CHECK(m.values == std::vector<float>{0.5f, 2.0f, 1.0f});
    CHECK_THROWS_AS(image::divide(a, image::Raster(3, 1, 3)), image::ImageError);
    CHECK_THROWS_WITH(image::Raster(2, 2, 1, std::vector<float>(3)),
                      Catch::Matchers::Contains("holding 3 values"));
}

TEST_CASE("colour_map maps channel 0 through OpenImageIO's maps into colour", "[image]") {
    const image::Raster unit(2, 1, 1, std::vector<float>{0.0f, 1.0f});
    const image::Raster c = image::colour_map(unit, "inferno");
    REQUIRE(c.channels == 3);
    REQUIRE(c.values.size() == 6);
    CHECK(c.at(0, 0)[0] < 0.05f); // inferno starts black
    CHECK(c.at(0, 0)[1] < 0.05f);
    CHECK(c.at(1, 0)[0] > 0.9f); // and ends pale yellow
    CHECK(c.at(1, 0)[1] > 0.9f);
    CHECK(c.at(1, 0)[2] < c.at(1, 0)[1]);
    CHECK_THROWS_AS(image::colour_map(unit, "no such map"), image::ImageError);
}

TEST_CASE("paste copies into place and leaves out what falls outside", "[image]") {
    const float grey[1] = {0.25f};
    image::Raster dst(4, 3, 1, grey);
    const image::Raster src(3, 2, 1, std::vector<float>{1, 2, 3, 4, 5, 6});
    image::paste(dst, 2, 2, src); // only (0, 0) and (1, 0) of src land inside
    const std::vector<float> expected = {0.25f, 0.25f, 0.25f, 0.25f, // row 0
                                         0.25f, 0.25f, 0.25f, 0.25f, // row 1
                                         0.25f, 0.25f, 1.0f,  2.0f};
    CHECK(dst.values == expected);
    image::paste(dst, 0, 0, src);
    CHECK(dst.at(0, 0)[0] == 1.0f);
    CHECK(dst.at(2, 1)[0] == 6.0f);
    CHECK(dst.at(3, 1)[0] == 0.25f);
    CHECK_THROWS_WITH(image::paste(dst, 0, 0, image::Raster(1, 1, 3)),
                      Catch::Matchers::Contains("differ in channels"));
}

TEST_CASE("render_text draws in the given colour, and a missing font is an error", "[image]") {
    const char* font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
    const float black[3] = {0, 0, 0};
    image::Raster r(40, 20, 3, black);
    if (std::filesystem::exists(font)) {
        image::render_text(r, 2, 16, "Ag", 16, font, {1.0f, 0.5f, 0.0f});
        int lit = 0;
        for (int y = 0; y < r.height; ++y)
            for (int x = 0; x < r.width; ++x) {
                const float* p = r.at(x, y);
                if (p[0] > 0.0f) {
                    ++lit;
                    CHECK(p[1] == Approx(0.5f * p[0]).margin(1e-6));
                    CHECK(p[2] == 0.0f);
                }
            }
        CHECK(lit > 20);
    }
    CHECK_THROWS_AS(image::render_text(r, 2, 16, "A", 16, "/no/such/font.ttf", {1, 1, 1}),
                    image::ImageError);
    CHECK_THROWS_WITH(image::render_text(r, 2, 16, "A", 16, font, {1, 1}),
                      Catch::Matchers::Contains("2 colour values"));
}

TEST_CASE("write_png writes a 3-channel raster as write_image writes a colour", "[image]") {
    test::TempDir dir;
    const image::AovImage img = gradient(5, 4);
    image::write_png(image::colour_of(img), dir.file("raster.png"));
    image::write_image(img, dir.file("image.png"));
    std::ifstream a(dir.file("raster.png"), std::ios::binary),
        b(dir.file("image.png"), std::ios::binary);
    const std::string bytes_a((std::istreambuf_iterator<char>(a)), {}),
        bytes_b((std::istreambuf_iterator<char>(b)), {});
    CHECK(!bytes_a.empty());
    CHECK(bytes_a == bytes_b);

    image::Raster bad = image::colour_of(img);
    bad.values[7] = std::nanf("");
    CHECK_THROWS_WITH(image::write_png(bad, dir.file("nan.png")),
                      Catch::Matchers::Contains("is NaN"));
    CHECK_THROWS_WITH(image::write_png(image::Raster(2, 2, 1), dir.file("grey.png")),
                      Catch::Matchers::Contains("from 3 channels, not 1"));
    CHECK_THROWS_AS(image::write_png(image::colour_of(img), dir.file("x.exr")), image::ImageError);
    CHECK(!std::filesystem::exists(dir.file("nan.png")));
}

// ---- The module: loaded on first use, found where image_file.h says --------------------------
//
// A process loads the module once, so each of these runs this test program again, on one
// hidden case (never run by CTest) that reports where the module came from.

namespace {

std::string self_exe() {
    return std::filesystem::read_symlink("/proc/self/exe").string();
}

// The file that /proc/self/maps names for the loaded module, or "" when it is not loaded.
std::string loaded_module() {
    std::ifstream maps("/proc/self/maps");
    for (std::string line; std::getline(maps, line);) {
        const auto at = line.find('/');
        if (at != std::string::npos &&
            line.find(image::io_module::kModuleFile) != std::string::npos)
            return line.substr(at);
    }
    return "";
}

// Runs `exe` on one hidden case of this file with `env` (NAME=value ...) before it; true when
// that case ran and passed (Catch2 exits 0 when no case matches).
bool run_case(const std::string& exe, const std::string& name, const std::string& env) {
    const auto r = test::run_command("env " + env + " '" + exe + "' '" + name + "'");
    CAPTURE(exe, name, env, r.output);
    CHECK(r.status == 0);
    CHECK(r.output.find("All tests passed") != std::string::npos);
    return r.status == 0 && r.output.find("All tests passed") != std::string::npos;
}

} // namespace

TEST_CASE("module child: loaded by the first image only and from MARCHLAB_TEST_MODULE",
          "[.module]") {
    test::TempDir dir;
    CHECK(image::file_kind("a.exr") == image::FileKind::Exr);
    image::check_writable(dir.file("a.png"));
    CHECK(loaded_module().empty()); // neither needs it
    image::write_image(gradient(3, 3), dir.file("a.png"));
    const char* expected = std::getenv("MARCHLAB_TEST_MODULE");
    REQUIRE(expected);
    CHECK(loaded_module() == expected);
}

TEST_CASE("module child: a module that cannot be loaded is named", "[.module]") {
    test::TempDir dir;
    const char* bad = std::getenv("MARCHLAB_IMAGE_IO");
    REQUIRE(bad);
    image::check_writable(dir.file("a.png"));     // needs no module
    for (int attempt = 0; attempt < 2; ++attempt) // the failure is remembered, not retried
        CHECK_THROWS_WITH(image::write_image(gradient(3, 3), dir.file("a.png")),
                          Catch::Matchers::Contains("cannot load marchlab's image module") &&
                              Catch::Matchers::Contains(std::string("tried ") + bad + " (") &&
                              Catch::Matchers::Contains("MARCHLAB_IMAGE_IO names it"));
    CHECK_THROWS_WITH(image::read_image(dir.file("a.png")),
                      Catch::Matchers::Contains("cannot load marchlab's image module"));
    CHECK(std::filesystem::is_empty(dir.path()));
}

TEST_CASE("the image module is loaded on first use, found beside an installed program, in the "
          "build tree or by MARCHLAB_IMAGE_IO",
          "[image]") {
    namespace fs = std::filesystem;
    const std::string exe = self_exe();
    const fs::path build_module = fs::canonical(image::io_module::kBuildTreeModule);
    const std::string child =
        "module child: loaded by the first image only and from MARCHLAB_TEST_MODULE";
    {
        // A test program in the build tree: the build tree's module.
        run_case(exe, child, "MARCHLAB_TEST_MODULE=" + build_module.string());
    }
    test::TempDir dir;
    {
        // An installed layout: <prefix>/bin/program, <prefix>/lib/marchlab/module (or the
        // configured libdir), which comes before the build tree's.
        const fs::path bin = dir.path() / "prefix" / "bin";
        const fs::path lib = (bin / image::io_module::kInstalledDir).lexically_normal();
        fs::create_directories(bin), fs::create_directories(lib);
        fs::copy_file(exe, bin / "program");
        fs::permissions(bin / "program", fs::perms::owner_all);
        fs::copy_file(build_module, lib / image::io_module::kModuleFile);
        run_case((bin / "program").string(), child,
                 "MARCHLAB_TEST_MODULE=" +
                     fs::canonical(lib / image::io_module::kModuleFile).string());
    }
    {
        // MARCHLAB_IMAGE_IO names another copy.
        const fs::path copy = dir.path() / "elsewhere" / image::io_module::kModuleFile;
        fs::create_directories(copy.parent_path());
        fs::copy_file(build_module, copy);
        run_case(exe, child,
                 "MARCHLAB_IMAGE_IO=" + copy.string() +
                     " MARCHLAB_TEST_MODULE=" + fs::canonical(copy).string());
    }
    // One that does not exist, and a file that is no module: refused with the path tried.
    const std::string refused = "module child: a module that cannot be loaded is named";
    const fs::path not_module = dir.path() / "not_a_module.so";
    std::ofstream(not_module) << "not a shared object";
    for (const fs::path& bad : {dir.path() / "missing.so", not_module})
        run_case(exe, refused, "MARCHLAB_IMAGE_IO=" + bad.string());
}
