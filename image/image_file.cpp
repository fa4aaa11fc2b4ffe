#include "image/image_file.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <unistd.h>

namespace image {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kExrChannels = {"R",   "G",   "B",    "Z",     "N.X",
                                               "N.Y", "N.Z", "mask", "steps", "id"};

std::string lower_extension(const std::string& path) {
    std::string ext = fs::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    return ext;
}

// Interleaves the planes into the EXR channel order above.
std::vector<float> interleave(const AovImage& img) {
    const size_t n = img.pixels(), nc = kExrChannels.size();
    std::vector<float> px(n * nc);
    for (size_t i = 0; i < n; ++i) {
        float* p = &px[i * nc];
        p[0] = img.rgb[3 * i], p[1] = img.rgb[3 * i + 1], p[2] = img.rgb[3 * i + 2];
        p[3] = img.z[i];
        p[4] = img.normal[3 * i], p[5] = img.normal[3 * i + 1], p[6] = img.normal[3 * i + 2];
        p[7] = img.mask[i], p[8] = img.steps[i], p[9] = img.id[i];
    }
    return px;
}

} // namespace

FileKind file_kind(const std::string& path) {
    const std::string ext = lower_extension(path);
    if (ext == ".png") return FileKind::Png;
    if (ext == ".exr") return FileKind::Exr;
    throw ImageError(path + ": unsupported output format \"" + ext + "\" (expected .png or .exr)");
}

void check_writable(const std::string& path) {
    file_kind(path);
    const fs::path dir =
        fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        throw ImageError(path + ": " +
                         (fs::exists(dir, ec) ? dir.string() + " is not a directory"
                                              : "output directory does not exist"));
    if (::access(dir.c_str(), W_OK) != 0)
        throw ImageError(path + ": output directory is not writable");
    if (fs::is_directory(path, ec)) throw ImageError(path + ": is a directory");
}

void write_image(const AovImage& img, const std::string& path, const Metadata& meta) {
    const FileKind kind = file_kind(path);
    if (kind == FileKind::Exr && !img.has_aovs())
        throw ImageError(path + ": an EXR needs the AOVs, which were not rendered");

    const bool exr = kind == FileKind::Exr;
    const int nc = exr ? int(kExrChannels.size()) : 3;
    OIIO::ImageSpec spec(img.width, img.height, nc,
                         exr ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
    if (exr) {
        spec.channelnames = kExrChannels;
        spec.z_channel = 3;
        spec.attribute("compression", "zip");
    }
    for (const auto& [key, value] : meta) spec.attribute(key, value);

    auto out = OIIO::ImageOutput::create(path);
    if (!out) throw ImageError(path + ": cannot create a writer: " + OIIO::geterror());
    const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
    std::vector<float> pixels = exr ? interleave(img) : img.rgb;
    // A NaN or Inf would be a silent wrong image (PNG clamps it away, EXR keeps it): refuse.
    for (size_t k = 0; k < pixels.size(); ++k) {
        if (std::isfinite(pixels[k])) continue;
        const size_t px = k / size_t(nc);
        throw ImageError(path + ": channel " +
                         (exr ? kExrChannels[k % size_t(nc)] : std::string(1, "RGB"[k % 3])) +
                         " of pixel (" + std::to_string(px % size_t(img.width)) + ", " +
                         std::to_string(px / size_t(img.width)) + ") is " +
                         (std::isnan(pixels[k]) ? "NaN" : "infinite") +
                         "; nothing written (a renderer bug: please report it)");
    }
    bool ok = out->open(tmp, spec) && out->write_image(OIIO::TypeDesc::FLOAT, pixels.data()) &&
              out->close();
    std::string err = ok ? "" : out->geterror();
    if (ok && std::rename(tmp.c_str(), path.c_str()) != 0)
        ok = false, err = "cannot rename into place";
    if (!ok) {
        std::remove(tmp.c_str());
        throw ImageError(path + ": write failed: " + err);
    }
}

AovImage read_image(const std::string& path) {
    auto in = OIIO::ImageInput::open(path);
    if (!in) throw ImageError(path + ": cannot open: " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    std::vector<float> px(size_t(spec.width) * spec.height * spec.nchannels);
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, px.data()))
        throw ImageError(path + ": cannot read: " + in->geterror());

    auto channel = [&](const std::string& name) {
        const auto it = std::find(spec.channelnames.begin(), spec.channelnames.end(), name);
        return it == spec.channelnames.end() ? -1 : int(it - spec.channelnames.begin());
    };
    const bool aovs = channel("Z") >= 0;
    AovImage img(spec.width, spec.height, aovs);
    const size_t n = img.pixels(), nc = size_t(spec.nchannels);
    auto copy = [&](const std::string& name, std::vector<float>& plane, size_t stride, size_t k) {
        const int c = channel(name);
        if (c < 0) throw ImageError(path + ": missing channel \"" + name + "\"");
        for (size_t i = 0; i < n; ++i) plane[i * stride + k] = px[i * nc + size_t(c)];
    };
    copy("R", img.rgb, 3, 0), copy("G", img.rgb, 3, 1), copy("B", img.rgb, 3, 2);
    if (aovs) {
        copy("Z", img.z, 1, 0);
        copy("N.X", img.normal, 3, 0), copy("N.Y", img.normal, 3, 1), copy("N.Z", img.normal, 3, 2);
        copy("mask", img.mask, 1, 0), copy("steps", img.steps, 1, 0), copy("id", img.id, 1, 0);
    }
    return img;
}

} // namespace image
