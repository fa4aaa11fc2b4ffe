#include "experiments/validate/figures.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace validate {
namespace {

const char* const kFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
const float kBackground[3] = {0.12f, 0.12f, 0.12f};

image::Raster blank(int w, int h) {
    return image::Raster(w, h, 3, kBackground);
}

// A missing font leaves the label out (the images stay useful without their labels).
void text(image::Raster& dst, int x, int y, const std::string& s, int size = 16) {
    try {
        image::render_text(dst, x, y, s, size, kFont, {0.95f, 0.95f, 0.95f});
    } catch (const image::ImageError&) {
    }
}

// Both hit the same top-level surface at pixel i (compare.h's different_surface).
bool same_surface(const image::AovImage& a, const image::AovImage& b, size_t i) {
    return std::lround(a.id[i]) == std::lround(b.id[i]);
}

// Maps values in [0, 1] (a 1-channel image) through the colour map.
image::Raster inferno(const image::Raster& unit) {
    return image::colour_map(unit, "inferno");
}

} // namespace

image::Raster colour(const image::AovImage& img) {
    return image::colour_of(img);
}

image::Raster dz_heatmap(const image::AovImage& a, const image::AovImage& b, int lo_exp,
                         int hi_exp) {
    const int w = a.width, h = a.height;
    std::vector<float> unit(a.pixels());
    for (size_t i = 0; i < a.pixels(); ++i) {
        const double dz = std::abs(double(a.z[i]) - double(b.z[i]));
        const double e = dz > 0.0 ? std::log10(dz) : double(lo_exp);
        unit[i] = float(std::clamp((e - lo_exp) / double(hi_exp - lo_exp), 0.0, 1.0));
    }
    image::Raster map = inferno(image::Raster(w, h, 1, std::move(unit)));
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const size_t i = size_t(y) * size_t(w) + size_t(x);
            const bool ha = a.mask[i] > 0.5f, hb = b.mask[i] > 0.5f;
            const bool same = ha && hb && same_surface(a, b, i);
            if (same) continue;
            const float cyan[3] = {0.0f, 1.0f, 1.0f}, magenta[3] = {1.0f, 0.0f, 1.0f},
                        grey[3] = {0.3f, 0.3f, 0.3f};
            map.set(x, y, ha != hb ? cyan : ha ? magenta : grey);
        }
    }

    // The colour bar: a gradient strip with one label per decade.
    const int bar_h = 14, label_h = 58, margin = 20;
    image::Raster out = blank(w, h + bar_h + label_h);
    image::paste(out, 0, 0, map);
    const int bw = std::max(1, w - 2 * margin);
    std::vector<float> ramp(size_t(bw) * bar_h);
    for (int y = 0; y < bar_h; ++y)
        for (int x = 0; x < bw; ++x)
            ramp[size_t(y) * bw + size_t(x)] = float(x) / float(std::max(1, bw - 1));
    image::paste(out, margin, h + 4, inferno(image::Raster(bw, bar_h, 1, std::move(ramp))));
    for (int e = lo_exp; e <= hi_exp; ++e) {
        const int x = margin + (e - lo_exp) * (bw - 1) / (hi_exp - lo_exp);
        text(out, std::max(0, x - 12), h + bar_h + 22, "1e" + std::to_string(e), 12);
    }
    text(out, margin, h + bar_h + 38, "|dZ|, scene units; cyan: one-sided hit", 12);
    text(out, margin, h + bar_h + 54, "magenta: both hit, different surfaces", 12);
    return out;
}

image::Raster mask_map(const image::AovImage& a, const image::AovImage& b) {
    image::Raster m(a.width, a.height, 3);
    for (int y = 0; y < a.height; ++y) {
        for (int x = 0; x < a.width; ++x) {
            const size_t i = size_t(y) * size_t(a.width) + size_t(x);
            const bool ha = a.mask[i] > 0.5f, hb = b.mask[i] > 0.5f;
            const float both[3] = {0.6f, 0.6f, 0.6f}, other[3] = {1, 0.85f, 0.1f},
                        only_a[3] = {1, 0.15f, 0.1f}, only_b[3] = {0.1f, 0.3f, 1},
                        none[3] = {0, 0, 0};
            m.set(x, y,
                  ha && hb ? (same_surface(a, b, i) ? both : other)
                  : ha     ? only_a
                  : hb     ? only_b
                           : none);
        }
    }
    return m;
}

image::Raster contact_sheet(const std::vector<image::Raster>& panels,
                            const std::vector<std::string>& captions) {
    const int gap = 10, caption_h = 26;
    int w = gap, h = 0;
    for (const auto& p : panels) w += p.width + gap, h = std::max(h, p.height);
    image::Raster sheet = blank(w, h + caption_h + gap);
    int x = gap;
    for (size_t i = 0; i < panels.size(); ++i) {
        image::paste(sheet, x, caption_h, panels[i]);
        if (i < captions.size()) text(sheet, x, caption_h - 8, captions[i]);
        x += panels[i].width + gap;
    }
    return sheet;
}

image::Raster stack(const std::vector<image::Raster>& rows) {
    int w = 0, h = 0;
    for (const auto& r : rows) w = std::max(w, r.width), h += r.height;
    image::Raster out = blank(w, h);
    int y = 0;
    for (const auto& r : rows) {
        image::paste(out, 0, y, r);
        y += r.height;
    }
    return out;
}

} // namespace validate
