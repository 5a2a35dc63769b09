#pragma once
// What goes between trial_read and a trial worker (internal to io, for osg_trial.cpp and
// osg_trial_worker.cpp), on the stream socket they share: a request - u64 length and the
// external images' folder, u64 length and the file's bytes - and a TrialAnswer. Both
// processes are this program, so integers go in the machine's own byte order.

#include <sys/socket.h>

#include <cerrno>
#include <cstddef>
#include <cstdint>

namespace semanticmesh::io::detail {

enum class WorkerVerdict : int32_t {
  Read,         // OSG's read returned (a scene or an error: the real read will say which)
  OutOfMemory,  // it threw bad_alloc (under the worker's memory cap)
};

struct TrialAnswer {
  WorkerVerdict verdict;
  int32_t retiring;  // 1: the worker ends after this answer (it has grown too much)
};

// What a worker sends first, once it can read: a program that does not is no worker of
// this build (under valgrind, /proc/self/exe is valgrind). Changes with the protocol.
inline constexpr uint32_t kTrialWorkerReady = 0x4f534201;

// The worker's socket in the worker process.
inline constexpr int kTrialWorkerFd = 3;

// No SIGPIPE when the other end is gone: false instead.
inline bool send_all(int fd, const void* data, size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = send(fd, p, size, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<size_t>(n);
  }
  return true;
}

inline bool recv_all(int fd, void* data, size_t size) {
  char* p = static_cast<char*>(data);
  while (size > 0) {
    const ssize_t n = recv(fd, p, size, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<size_t>(n);
  }
  return true;
}

}  // namespace semanticmesh::io::detail
