#include "progress.h"

#include <algorithm>
#include <cstdio>
#include <unistd.h>

namespace frustra::app {

namespace {
// On a terminal every percent redraws the bar; in a log, every tenth.
bool on_terminal() {
  static const bool tty = ::isatty(2);
  return tty;
}
}  // namespace

void ProgressBar::update(double fraction, std::uint64_t count) {
  if (!enabled_) return;
  int percent = std::clamp(int(fraction * 100.0), 0, 100);
  if (!on_terminal()) percent -= percent % 10;
  int shown = shown_.load();
  while (percent > shown) {
    if (shown_.compare_exchange_weak(shown, percent)) {
      std::lock_guard lock(mutex_);
      draw(percent, count);
      return;
    }
  }
  if (count_name_.empty()) return;
  // The same percentage for a while: show the work moving, from one thread
  // at a time (the others do not wait for the lock).
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock) return;
  const auto every = std::chrono::seconds(on_terminal() ? 1 : 10);
  if (std::chrono::steady_clock::now() - drawn_ >= every) draw(shown_.load(), count);
}

void ProgressBar::draw(int percent, std::uint64_t count) {
  if (done_) return;
  const int width = 40, filled = std::max(percent, 0) * width / 100;
  std::string detail;
  if (!count_name_.empty()) detail = "  " + std::to_string(count) + " " + count_name_;
  std::fprintf(stderr, on_terminal() ? "\r%-12s [%s%s] %3d%%%s" : "%-12s [%s%s] %3d%%%s\n", label_.c_str(),
               std::string(filled, '#').c_str(), std::string(width - filled, ' ').c_str(), std::max(percent, 0),
               detail.c_str());
  std::fflush(stderr);
  drawn_ = std::chrono::steady_clock::now();
}

void ProgressBar::note(const std::string& line) {
  std::lock_guard lock(mutex_);
  std::fprintf(stderr, "%s%s\n", enabled_ && on_terminal() && !done_ && shown_.load() >= 0 ? "\n" : "", line.c_str());
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (!enabled_) return;
  update(1.0);
  std::lock_guard lock(mutex_);
  if (!done_ && ::isatty(2)) std::fprintf(stderr, "\n");
  done_ = true;
}

}  // namespace frustra::app
