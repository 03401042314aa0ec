#include "progress.hpp"

#include <cstdio>

#include <unistd.h>

namespace bsn_render {

Progress::Progress(std::string title, int total)
    : title_(std::move(title)), total_(total > 0 ? total : 1), stepPercent_(isatty(STDERR_FILENO) ? 1 : 10) {}

void Progress::step() {
    if (title_.empty()) return;
    const std::lock_guard lock(mutex_);
    ++done_;
    const int percent = 100 * done_ / total_ / stepPercent_ * stepPercent_;
    if (percent != shown_) draw(percent);
}

void Progress::finish() {
    if (title_.empty()) return;
    const std::lock_guard lock(mutex_);
    if (shown_ != 100) draw(100);
    std::fputc('\n', stderr);
}

void Progress::draw(int percent) {
    constexpr int width = 30;
    const int filled = width * percent / 100;
    std::fprintf(stderr, "\r%-24s [%.*s%.*s] %3d%%", title_.c_str(), filled, "##############################",
                 width - filled, "..............................", percent);
    std::fflush(stderr);
    shown_ = percent;
}

}  // namespace bsn_render
