// marchlab_image_io.so: PNG and EXR, and raster.h's operations, through OpenImageIO, behind the
// table of image_io_module.h.
#include "image/image_io_module.h"

#include <OpenImageIO/imagebufalgo.h>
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
        if (r.full_width > 0 && r.full_height > 0) {
            spec.x = r.x, spec.y = r.y;
            spec.full_x = 0, spec.full_y = 0;
            spec.full_width = r.full_width, spec.full_height = r.full_height;
        }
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

// A raster as an ImageBuf over its own values (no copy; written through by in-place operations).
OIIO::ImageBuf wrap(const Raster& r) {
    return OIIO::ImageBuf(OIIO::ImageSpec(r.width, r.height, r.channels, OIIO::TypeDesc::FLOAT),
                          const_cast<float*>(r.values.data()));
}

// An operation's result into `out`; false with the message when it failed.
bool take(const OIIO::ImageBuf& b, Raster& out, std::string& error) {
    if (b.has_error() || !b.initialized()) {
        error = b.has_error() ? b.geterror() : "no result";
        return false;
    }
    const OIIO::ImageSpec& spec = b.spec();
    out.width = spec.width, out.height = spec.height, out.channels = spec.nchannels;
    out.values.assign(out.pixels() * size_t(out.channels), 0.0f);
    if (!b.get_pixels(b.roi(), OIIO::TypeDesc::FLOAT, out.values.data())) {
        error = b.geterror();
        return false;
    }
    return true;
}

bool compare(const Raster& a, const Raster& b, float fail, float warn, Difference& out,
             std::string& error) try {
    // r.error is not looked at: OpenImageIO sets it whenever a value fails (raster.cpp has
    // checked that the images match, the only real error).
    const auto r = OIIO::ImageBufAlgo::compare(wrap(a), wrap(b), fail, warn);
    out.mean_error = r.meanerror, out.rms_error = r.rms_error, out.max_error = r.maxerror;
    out.psnr = r.PSNR;
    out.max_x = r.maxx, out.max_y = r.maxy, out.max_channel = r.maxc;
    out.warnings = static_cast<long long>(r.nwarn);
    out.failures = static_cast<long long>(r.nfail);
    return true;
} catch (const std::exception& e) {
    error = e.what();
    return false;
}

bool arith(Arith op, const Raster& a, const Raster& b, float k, Raster& out,
           std::string& error) try {
    switch (op) {
    case Arith::AbsoluteDifference:
        return take(OIIO::ImageBufAlgo::absdiff(wrap(a), wrap(b)), out, error);
    case Arith::Divide:
        return take(OIIO::ImageBufAlgo::div(wrap(a), wrap(b)), out, error);
    case Arith::MultiplyByConstant:
        return take(OIIO::ImageBufAlgo::mul(wrap(a), k), out, error);
    }
    error = "unknown operation";
    return false;
} catch (const std::exception& e) {
    error = e.what();
    return false;
}

bool colour_map(const Raster& values, const std::string& map, Raster& out, std::string& error) try {
    return take(OIIO::ImageBufAlgo::color_map(wrap(values), 0, map), out, error);
} catch (const std::exception& e) {
    error = e.what();
    return false;
}

bool paste(Raster& dst, int x, int y, const Raster& src, std::string& error) try {
    OIIO::ImageBuf d = wrap(dst);
    if (!OIIO::ImageBufAlgo::paste(d, x, y, 0, 0, wrap(src))) {
        error = d.geterror();
        return false;
    }
    return true;
} catch (const std::exception& e) {
    error = e.what();
    return false;
}

bool render_text(Raster& dst, int x, int y, const std::string& text, int size,
                 const std::string& font, const std::vector<float>& colour,
                 std::string& error) try {
    OIIO::ImageBuf d = wrap(dst);
    if (!OIIO::ImageBufAlgo::render_text(d, x, y, text, size, font, colour)) {
        error = d.geterror();
        return false;
    }
    return true;
} catch (const std::exception& e) {
    error = e.what();
    return false;
}

constexpr Table kTable = {kAbiVersion, write, read, compare, arith, colour_map, paste, render_text};

} // namespace
} // namespace image::io_module

extern "C" __attribute__((visibility("default"))) const image::io_module::Table*
marchlab_image_io_table() {
    return &image::io_module::kTable;
}
