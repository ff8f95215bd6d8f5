// A progress bar on stderr, safe to update from any thread; it redraws only
// when the whole percentage changes.
#pragma once

#include <atomic>
#include <mutex>
#include <string>

namespace frustra::app {

class ProgressBar {
 public:
  ProgressBar(std::string label, bool enabled) : label_(std::move(label)), enabled_(enabled) {}
  ~ProgressBar() { finish(); }
  void update(double fraction);
  void finish();

 private:
  std::string label_;
  bool enabled_;
  std::atomic<int> shown_{-1};
  std::mutex mutex_;
  bool done_ = false;
};

}  // namespace frustra::app
