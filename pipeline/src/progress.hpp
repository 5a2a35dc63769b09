#pragma once
// Progress of a long job (internal to pipeline): counters the job's nodes bump, and a
// thread that hands their state to JobEvents::on_progress every progress_period and once
// more at the end. Nothing runs without an on_progress.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

#include "semanticmesh/pipeline/job_events.hpp"

namespace semanticmesh::pipeline {

class Progress {
 public:
  Progress(const JobEvents& events, std::string label, size_t tiles, size_t buildings,
           size_t components);
  ~Progress();  // stops the reporter and reports the last state
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void tile_done() { ++tiles_done_; }
  void building_done(size_t components) {
    ++buildings_done_;
    components_done_ += components;
  }

 private:
  ProgressState state() const;
  void loop();

  const JobEvents& events_;
  std::string label_;
  size_t tiles_, buildings_, components_;
  std::atomic<size_t> tiles_done_{0}, buildings_done_{0}, components_done_{0};
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace semanticmesh::pipeline
