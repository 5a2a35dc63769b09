#include "progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace semanticmesh::pipeline {

Progress::Progress(std::string label, size_t tiles, size_t buildings, size_t components)
    : label_(std::move(label)),
      tiles_(tiles),
      buildings_(buildings),
      components_(components),
      start_(std::chrono::steady_clock::now()),
      live_(isatty(STDERR_FILENO) != 0),
      thread_([this] { loop(); }) {}

Progress::~Progress() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
  std::fprintf(stderr, "%s%s\n", live_ ? "\r\033[K" : "", line().c_str());
}

std::string Progress::line() const {
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const size_t done = components_done_.load();
  const double rate = seconds > 0 ? static_cast<double>(done) / seconds : 0.0;
  char buf[256];
  int n = std::snprintf(buf, sizeof buf,
                        "%s: tiles %zu/%zu, buildings %zu/%zu, components %zu/%zu (%.0f/s), %.0f s",
                        label_.c_str(), tiles_done_.load(), tiles_, buildings_done_.load(),
                        buildings_, done, components_, rate, seconds);
  if (rate > 0 && done < components_ && n > 0 && static_cast<size_t>(n) < sizeof buf) {
    std::snprintf(buf + n, sizeof buf - static_cast<size_t>(n), ", ETA %.0f s",
                  std::ceil(static_cast<double>(components_ - done) / rate));
  }
  return buf;
}

void Progress::loop() {
  const auto period = live_ ? std::chrono::milliseconds(250) : std::chrono::milliseconds(5000);
  std::unique_lock<std::mutex> lock(mutex_);
  while (!wake_.wait_for(lock, period, [this] { return stop_; })) {
    if (live_)
      std::fprintf(stderr, "\r\033[K%s", line().c_str());
    else
      std::fprintf(stderr, "%s\n", line().c_str());
  }
}

}  // namespace semanticmesh::pipeline
