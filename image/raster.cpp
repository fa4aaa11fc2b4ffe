#include "image/raster.h"

#include "image/image_io_module.h"

#include <algorithm>

namespace image {
namespace {

std::string shape(const Raster& r) {
    return std::to_string(r.width) + "x" + std::to_string(r.height) + " with " +
           std::to_string(r.channels) + " channel" + (r.channels == 1 ? "" : "s");
}

void check_valid(const Raster& r, const char* op) {
    if (r.width <= 0 || r.height <= 0 || r.channels <= 0 ||
        r.values.size() != r.pixels() * size_t(r.channels))
        throw ImageError(std::string(op) + ": a " + shape(r) + " image holding " +
                         std::to_string(r.values.size()) + " values (a bug: please report it)");
}

void check_same(const Raster& a, const Raster& b, const char* op) {
    check_valid(a, op), check_valid(b, op);
    if (a.width != b.width || a.height != b.height || a.channels != b.channels)
        throw ImageError(std::string(op) + ": images differ in size (" + shape(a) + ", " +
                         shape(b) + ")");
}

void check(bool ok, const char* op, const std::string& error) {
    if (!ok) throw ImageError(std::string(op) + ": " + error);
}

Raster arith(io_module::Arith op, const char* name, const Raster& a, const Raster& b, float k) {
    Raster out;
    std::string err;
    check(io_module::table(name).arith(op, a, b, k, out, err), name, err);
    return out;
}

} // namespace

Raster::Raster(int w, int h, int c, const float* fill)
    : width(w), height(h), channels(c),
      values(size_t(std::max(w, 0)) * size_t(std::max(h, 0)) * size_t(std::max(c, 0)), 0.0f) {
    if (fill && c > 0)
        for (size_t i = 0; i < values.size(); ++i) values[i] = fill[i % size_t(c)];
}

Raster::Raster(int w, int h, int c, std::vector<float> v)
    : width(w), height(h), channels(c), values(std::move(v)) {
    check_valid(*this, "image");
}

void Raster::set(int x, int y, const float* v) {
    std::copy(v, v + channels, at(x, y));
}

Raster colour_of(const AovImage& img) {
    return Raster(img.width, img.height, 3, img.rgb);
}

Difference compare_images(const Raster& a, const Raster& b, float fail_threshold,
                          float warn_threshold) {
    const char* op = "image comparison";
    check_same(a, b, op);
    Difference d;
    std::string err;
    check(io_module::table(op).compare(a, b, fail_threshold, warn_threshold, d, err), op, err);
    return d;
}

Raster absolute_difference(const Raster& a, const Raster& b) {
    check_same(a, b, "absolute difference");
    return arith(io_module::Arith::AbsoluteDifference, "absolute difference", a, b, 0.0f);
}

Raster divide(const Raster& a, const Raster& b) {
    check_same(a, b, "division");
    return arith(io_module::Arith::Divide, "division", a, b, 0.0f);
}

Raster multiply(const Raster& a, float k) {
    check_valid(a, "multiplication");
    return arith(io_module::Arith::MultiplyByConstant, "multiplication", a, a, k);
}

Raster colour_map(const Raster& values, const std::string& map) {
    const std::string op = "colour map " + map;
    check_valid(values, op.c_str());
    Raster out;
    std::string err;
    check(io_module::table(op).colour_map(values, map, out, err), op.c_str(), err);
    return out;
}

void paste(Raster& dst, int x, int y, const Raster& src) {
    const char* op = "paste";
    check_valid(dst, op), check_valid(src, op);
    if (dst.channels != src.channels)
        throw ImageError(std::string(op) + ": images differ in channels (" + shape(dst) + ", " +
                         shape(src) + ")");
    std::string err;
    check(io_module::table(op).paste(dst, x, y, src, err), op, err);
}

void render_text(Raster& dst, int x, int y, const std::string& text, int size,
                 const std::string& font, const std::vector<float>& colour) {
    const std::string op = "text \"" + text + "\"";
    check_valid(dst, op.c_str());
    if (colour.size() != size_t(dst.channels))
        throw ImageError(op + ": " + std::to_string(colour.size()) + " colour values for " +
                         shape(dst));
    std::string err;
    check(io_module::table(op).render_text(dst, x, y, text, size, font, colour, err), op.c_str(),
          err);
}

void write_png(const Raster& rgb, const std::string& path, const Metadata& meta) {
    if (file_kind(path) != FileKind::Png) throw ImageError(path + ": not a .png path");
    check_valid(rgb, path.c_str());
    if (rgb.channels != 3)
        throw ImageError(path + ": a PNG is written from 3 channels, not " +
                         std::to_string(rgb.channels));
    AovImage img;
    img.width = rgb.width, img.height = rgb.height;
    img.rgb = rgb.values;
    write_image(img, path, meta);
}

} // namespace image
