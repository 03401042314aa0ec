#pragma once
// A progress bar on stderr, safe to advance from any thread. On a terminal it redraws in place
// at every percent; into a file or pipe it writes every 10% only, so logs stay short.

#include <mutex>
#include <string>

namespace bsn_render {

class Progress {
public:
    /// `title` empty: silent. `total` steps make 100%.
    Progress(std::string title, int total);
    void step();     ///< one more step done; redraws when the percentage changes
    void finish();   ///< ends the bar's line

private:
    void draw(int percent);

    std::string title_;
    int total_, done_ = 0, shown_ = -1;
    int stepPercent_;  // redraw granularity: 1 on a terminal, 10 otherwise
    std::mutex mutex_;
};

}  // namespace bsn_render
