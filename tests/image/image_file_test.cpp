// image/image_file.h: files written through OpenImageIO and read back.
#include "image/image_file.h"
#include "tests/support/temp_dir.h"

#include <OpenImageIO/imageio.h>
#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace {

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
    const auto& names = in->spec().channelnames;
    CHECK(std::find(names.begin(), names.end(), "Z") != names.end());
    CHECK(in->spec().get_string_attribute("marchlab:command") == "unit test");
    CHECK(in->spec().format == OIIO::TypeDesc::FLOAT);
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
