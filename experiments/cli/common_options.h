// The options every subcommand that renders spells the same way: --width, --height, --spp,
// --seed (the render settings, over the scene file's), --threads and -q/--quiet.
//
// A lone --width or --height keeps the scene file's aspect ratio: the other side is scaled
// to match and rounded to the nearest pixel (at least 1), as an image viewer resizes.
#pragma once

#include "scenes/scene_desc.h"

#include <CLI/CLI.hpp>

#include <cstdint>
#include <optional>

namespace cli {

inline constexpr int kMaxSide = 32768; // pixels, either side

struct ImageOptions {
    std::optional<int> width, height, spp;
    std::optional<std::uint32_t> seed;

    // `base` (the scene file's settings) with these overrides. Throws std::invalid_argument
    // when the side derived from the aspect ratio exceeds kMaxSide.
    scene::ImageSettings apply(const scene::ImageSettings& base) const;
};

enum class ImageFlags { SizeOnly, SizeAndSpp, All };

void add_image_options(CLI::App* cmd, ImageOptions& opts, ImageFlags which = ImageFlags::All);
void add_threads_option(CLI::App* cmd, int& threads);
void add_quiet_flag(CLI::App* cmd, bool& quiet,
                    const char* what = "No progress and no summary lines");

// The threads a run used: `threads`, or all hardware threads for 0.
int threads_used(int threads);

} // namespace cli
