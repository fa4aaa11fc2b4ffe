#include "experiments/cli/common_options.h"

#include "experiments/cli/option_checks.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>

namespace cli {

scene::ImageSettings ImageOptions::apply(const scene::ImageSettings& base) const {
    scene::ImageSettings s = base;
    const double aspect = double(base.width) / double(base.height);
    if (width && height) {
        s.width = *width, s.height = *height;
    } else if (width) {
        s.width = *width;
        s.height = std::max(1, int(std::lround(*width / aspect)));
    } else if (height) {
        s.height = *height;
        s.width = std::max(1, int(std::lround(*height * aspect)));
    }
    if (s.width > kMaxSide || s.height > kMaxSide)
        throw std::invalid_argument(std::string(width ? "--width " + std::to_string(*width)
                                                      : "--height " + std::to_string(*height)) +
                                    " keeps the scene's aspect ratio, which makes the image " +
                                    std::to_string(s.width) + "x" + std::to_string(s.height) +
                                    ", over " + std::to_string(kMaxSide) +
                                    " on a side; give both --width and --height");
    if (spp) s.spp = *spp;
    if (seed) s.seed = *seed;
    return s;
}

void add_image_options(CLI::App* cmd, ImageOptions& o, ImageFlags which) {
    cmd->add_option("--width", o.width,
                    "Image width in pixels (overrides the scene; alone, the height follows the "
                    "scene's aspect ratio)")
        ->transform(int_range(1, kMaxSide));
    cmd->add_option("--height", o.height,
                    "Image height in pixels (overrides the scene; alone, the width follows the "
                    "scene's aspect ratio)")
        ->transform(int_range(1, kMaxSide));
    if (which == ImageFlags::SizeOnly) return;
    cmd->add_option("--spp", o.spp, "Samples per pixel; 1 = the pixel centre (overrides the scene)")
        ->transform(int_range(1, 65536));
    if (which == ImageFlags::SizeAndSpp) return;
    cmd->add_option("--seed", o.seed, "Seed of the sample jitter (overrides the scene)")
        ->transform(int_range(0, 4294967295LL));
}

void add_threads_option(CLI::App* cmd, int& threads) {
    cmd->add_option("--threads", threads, "CPU threads; 0 = all, 1 = the serial baseline")
        ->transform(int_range(0, 4096))
        ->capture_default_str();
}

void add_quiet_flag(CLI::App* cmd, bool& quiet, const char* what) {
    cmd->add_flag("-q,--quiet", quiet, what);
}

int threads_used(int threads) {
    return threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));
}

} // namespace cli
