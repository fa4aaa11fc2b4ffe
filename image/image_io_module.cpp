// marchlab_image_io.so: PNG and EXR through OpenImageIO, behind the table of image_io_module.h.
#include "image/image_io_module.h"

#include <OpenImageIO/imageio.h>

#include <exception>

namespace image::io_module {
namespace {

bool write(const WriteRequest& r, std::string& error) try {
    const Pixels& px = *r.pixels;
    const bool exr = r.format == "openexr";
    const int nc = int(px.names.size());
    OIIO::ImageSpec spec(px.width, px.height, nc,
                         exr ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
    if (exr) {
        spec.channelnames = px.names;
        for (int c = 0; c < nc; ++c)
            if (px.names[size_t(c)] == "Z") spec.z_channel = c;
        bool mixed = false;
        for (const bool h : r.half) mixed |= h;
        if (mixed) {
            for (const bool h : r.half)
                spec.channelformats.push_back(h ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT);
        }
        spec.attribute("compression", "zip");
    }
    for (const auto& [key, value] : r.attributes) spec.attribute(key, value);

    auto out = OIIO::ImageOutput::create(r.format);
    if (!out) {
        error = "cannot create a writer: " + OIIO::geterror();
        return false;
    }
    if (!out->open(r.path, spec) || !out->write_image(OIIO::TypeDesc::FLOAT, px.values.data()) ||
        !out->close()) {
        error = out->geterror();
        return false;
    }
    return true;
} catch (const std::exception& e) {
    error = e.what();
    return false;
}

bool read(const std::string& path, Pixels& out, std::string& error) try {
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
        error = "cannot open: " + OIIO::geterror();
        return false;
    }
    const OIIO::ImageSpec& spec = in->spec();
    out.width = spec.width, out.height = spec.height;
    out.names = spec.channelnames;
    out.values.assign(size_t(spec.width) * size_t(spec.height) * size_t(spec.nchannels), 0.0f);
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, out.values.data())) {
        error = "cannot read: " + in->geterror();
        return false;
    }
    return true;
} catch (const std::exception& e) {
    error = e.what();
    return false;
}

constexpr Table kTable = {kAbiVersion, write, read};

} // namespace
} // namespace image::io_module

extern "C" __attribute__((visibility("default"))) const image::io_module::Table*
marchlab_image_io_table() {
    return &image::io_module::kTable;
}
