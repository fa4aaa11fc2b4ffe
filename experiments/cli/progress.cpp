#include "experiments/cli/progress.h"

#include "experiments/cli/eta.h"

#include <chrono>
#include <cstdio>
#include <optional>
#include <unistd.h>

ProgressBar::ProgressBar(const std::atomic<std::int64_t>& done, std::int64_t total, bool enabled)
    : done_(done), total_(total) {
    if (enabled && ::isatty(STDERR_FILENO)) thread_ = std::thread([this] { run(); });
}

ProgressBar::~ProgressBar() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stop_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
    if (drawn_) std::fprintf(stderr, "\r\033[K");
}

void ProgressBar::run() {
    using clock = std::chrono::steady_clock;
    const auto start = clock::now();
    cli::EtaEstimator eta;
    std::unique_lock<std::mutex> lock(mutex_);
    while (!wake_.wait_for(lock, std::chrono::milliseconds(200), [this] { return stop_; })) {
        const double elapsed = std::chrono::duration<double>(clock::now() - start).count();
        if (elapsed < 1.0) continue;
        const double f = total_ > 0 ? double(done_.load()) / double(total_) : 0.0;
        const int width = 40, filled = int(f * width);
        char bar[width + 1];
        for (int i = 0; i < width; ++i) bar[i] = i < filled ? '#' : '.';
        bar[width] = '\0';
        const std::optional<double> left = eta.update(elapsed, f);
        char left_text[48] = "estimating the time left";
        if (left) std::snprintf(left_text, sizeof left_text, "~%.0f s left", *left);
        std::fprintf(stderr, "\r[%s] %5.1f%%  %.0f s elapsed, %s\033[K", bar, 100.0 * f, elapsed,
                     left_text);
        std::fflush(stderr);
        drawn_ = true;
    }
}
