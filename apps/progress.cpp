#include "progress.h"

#include <algorithm>
#include <cstdio>
#include <unistd.h>

namespace frustra::app {

void ProgressBar::update(double fraction) {
  if (!enabled_) return;
  // On a terminal every percent redraws the bar; in a log, every tenth.
  static const bool tty = ::isatty(2);
  int percent = std::clamp(int(fraction * 100.0), 0, 100);
  if (!tty) percent -= percent % 10;
  int shown = shown_.load();
  while (percent > shown) {
    if (shown_.compare_exchange_weak(shown, percent)) {
      std::lock_guard lock(mutex_);
      if (done_) return;
      const int width = 40, filled = percent * width / 100;
      std::fprintf(stderr, tty ? "\r%-12s [%s%s] %3d%%" : "%-12s [%s%s] %3d%%\n", label_.c_str(), std::string(filled, '#').c_str(),
                   std::string(width - filled, ' ').c_str(), percent);
      std::fflush(stderr);
      return;
    }
  }
}

void ProgressBar::finish() {
  if (!enabled_) return;
  update(1.0);
  std::lock_guard lock(mutex_);
  if (!done_ && ::isatty(2)) std::fprintf(stderr, "\n");
  done_ = true;
}

}  // namespace frustra::app
