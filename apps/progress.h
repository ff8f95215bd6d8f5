// A progress bar on stderr, safe to update from any thread; it redraws when
// the whole percentage changes (in a log: every tenth) and, for a bar that
// counts its work (`count_name`), at most every second on a terminal and every
// ten seconds in a log, so that a long stretch of work at one percentage
// still shows it moving.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace frustra::app {

class ProgressBar {
 public:
  ProgressBar(std::string label, bool enabled, std::string count_name = {})
      : label_(std::move(label)), count_name_(std::move(count_name)), enabled_(enabled) {}
  ~ProgressBar() { finish(); }
  // `count`: the work done so far, shown for a bar with a count name.
  void update(double fraction, std::uint64_t count = 0);
  // A line of its own above the bar (a warning while the work goes on).
  void note(const std::string& line);
  void finish();

 private:
  void draw(int percent, std::uint64_t count);

  std::string label_, count_name_;
  bool enabled_;
  std::atomic<int> shown_{-1};
  std::mutex mutex_;
  bool done_ = false;
  std::chrono::steady_clock::time_point drawn_ = std::chrono::steady_clock::now();
};

}  // namespace frustra::app
