#include "progress.hpp"

namespace semanticmesh::pipeline {

Progress::Progress(const JobEvents& events, std::string label, size_t tiles, size_t buildings,
                   size_t components)
    : events_(events),
      label_(std::move(label)),
      tiles_(tiles),
      buildings_(buildings),
      components_(components),
      start_(std::chrono::steady_clock::now()) {
  if (events_.on_progress) thread_ = std::thread([this] { loop(); });
}

Progress::~Progress() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
  events_.on_progress(state(), true);
}

ProgressState Progress::state() const {
  ProgressState s;
  s.label = label_;
  s.tiles_done = tiles_done_.load();
  s.tiles = tiles_;
  s.buildings_done = buildings_done_.load();
  s.buildings = buildings_;
  s.components_done = components_done_.load();
  s.components = components_;
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  return s;
}

void Progress::loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!wake_.wait_for(lock, events_.progress_period, [this] { return stop_; }))
    events_.on_progress(state(), false);
}

}  // namespace semanticmesh::pipeline
