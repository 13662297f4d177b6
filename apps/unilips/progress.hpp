#pragma once
// Terminal progress bar with rate and ETA, redrawn in place on a TTY and printed every 10 % to
// logs otherwise.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace unilips::app {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label)
      : label_(std::move(label)),
        start_(std::chrono::steady_clock::now()),
        tty_(isatty(fileno(stderr))) {}

  void update(int done, int total) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double rate = done > 0 ? done / std::max(elapsed, 1e-9) : 0;
    const double eta = rate > 0 ? (total - done) / rate : 0;
    const int pct = total > 0 ? 100 * done / total : 100;
    if (!tty_ && pct < last_pct_ + 10 && done != total) return;
    last_pct_ = pct;
    constexpr int kWidth = 30;
    const int fill = total > 0 ? kWidth * done / total : kWidth;
    std::fprintf(stderr, "%s%-10s [%s%s] %3d%% %d/%d  %.1f/s  ETA %.0fs%s", tty_ ? "\r" : "",
                 label_.c_str(), std::string(fill, '#').c_str(),
                 std::string(kWidth - fill, '.').c_str(), pct, done, total, rate, eta,
                 tty_ && done < total ? "" : "\n");
    std::fflush(stderr);
  }

 private:
  std::string label_;
  std::chrono::steady_clock::time_point start_;
  bool tty_;
  int last_pct_ = -100;
};

}  // namespace unilips::app
