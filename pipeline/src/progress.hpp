#pragma once
// Progress of a long job on stderr (internal to pipeline): on a terminal one live line,
// redrawn a few times a second; otherwise (a log file, CI) a line every few seconds.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

namespace semanticmesh::pipeline {

class Progress {
 public:
  Progress(std::string label, size_t tiles, size_t buildings, size_t components);
  ~Progress();  // stops the reporter and prints the last state on its own line
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void tile_done() { ++tiles_done_; }
  void building_done(size_t components) {
    ++buildings_done_;
    components_done_ += components;
  }

 private:
  std::string line() const;
  void loop();

  std::string label_;
  size_t tiles_, buildings_, components_;
  std::atomic<size_t> tiles_done_{0}, buildings_done_{0}, components_done_{0};
  std::chrono::steady_clock::time_point start_;
  bool live_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace semanticmesh::pipeline
