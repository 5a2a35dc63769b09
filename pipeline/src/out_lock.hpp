#pragma once
// One run per output folder at a time (internal to the run): an exclusive flock on
// OUT/run.lock, held while the run lives. The kernel drops it whenever the process ends,
// a crash or SIGKILL included, so a killed run never blocks its --resume; the file holds
// the holder's pid for the refusal, and a run that ends removes it.

#include <filesystem>
#include <optional>
#include <string>

#include "semanticmesh/core/diagnostics.hpp"

namespace semanticmesh::pipeline {

class OutLock {
 public:
  // The lock on `out` (the folder made first, durably), or nothing and `error` says why
  // (the folder, the lock file, or another run's pid).
  static std::optional<OutLock> take(const std::filesystem::path& out, Diagnostics& error);
  OutLock(OutLock&& other) noexcept;
  OutLock& operator=(OutLock&&) = delete;
  OutLock(const OutLock&) = delete;
  ~OutLock();

 private:
  OutLock(std::filesystem::path file, int fd) : file_(std::move(file)), fd_(fd) {}
  std::filesystem::path file_;
  int fd_ = -1;
};

}  // namespace semanticmesh::pipeline
