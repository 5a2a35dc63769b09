#include "out_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "semanticmesh/io/durable_file.hpp"

namespace semanticmesh::pipeline {

std::optional<OutLock> OutLock::take(const std::filesystem::path& out, Diagnostics& error) {
  if (Diagnostics made = io::create_folders(out); made.has_errors()) {
    error.append(made);
    return std::nullopt;
  }
  const std::filesystem::path file = out / "run.lock";
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    error.error(file.string(), 0,
                std::string("cannot open the run's lock file: ") + std::strerror(errno));
    return std::nullopt;
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    char pid[32] = {};
    const ssize_t n = ::pread(fd, pid, sizeof pid - 1, 0);
    std::string holder = n > 0 ? std::string(pid, static_cast<size_t>(n)) : std::string();
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' '))
      holder.pop_back();
    error.error(out.string(), 0,
                "another run is using this --out" +
                    (holder.empty() ? std::string() : " (pid " + holder + ")") +
                    "; wait for it to end, or choose another --out");
    ::close(fd);
    return std::nullopt;
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) < 0) {
    // The lock holds without the pid; a refused run then just names no pid.
  }
  return OutLock(file, fd);
}

OutLock::OutLock(OutLock&& other) noexcept : file_(std::move(other.file_)), fd_(other.fd_) {
  other.fd_ = -1;
}

OutLock::~OutLock() {
  if (fd_ < 0) return;
  std::error_code ec;
  std::filesystem::remove(file_, ec);  // while still holding it: no other run took it yet
  ::close(fd_);
}

}  // namespace semanticmesh::pipeline
