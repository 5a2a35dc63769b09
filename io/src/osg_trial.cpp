#include "osg_trial.hpp"

#include <poll.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <new>
#include <sstream>

namespace semanticmesh::io::detail {
namespace {

constexpr int kOutOfMemory = 3;

// The process's address space now (bytes), from /proc/self/statm; 0 when unknown.
uint64_t address_space_bytes() {
  std::ifstream statm("/proc/self/statm");
  uint64_t pages = 0;
  if (!(statm >> pages)) return 0;
  return pages * static_cast<uint64_t>(sysconf(_SC_PAGESIZE));
}

}  // namespace

// Under a sanitizer (scripts/test --sanitize, scripts/fuzz) its death callback - libFuzzer
// sets one that saves the input as a finding - is the parent's too; weak: absent otherwise.
extern "C" void __sanitizer_set_death_callback(void (*callback)()) __attribute__((weak));

namespace {

[[noreturn]] void child(const osgDB::ReaderWriter& rw, const std::string& bytes,
                        const osgDB::Options* options, uint64_t memory_cap, int done_fd) {
  (void)done_fd;  // held open until exit: its closing tells the parent
  // A crash here is the answer, not an event of the parent's: the handlers it inherited
  // (a crash reporter, a sanitizer's, a fuzzer's) must not run in the child.
  for (const int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGALRM})
    std::signal(sig, SIG_DFL);
  if (__sanitizer_set_death_callback) __sanitizer_set_death_callback(nullptr);
  if (memory_cap > 0) {
    const rlimit limit{memory_cap, memory_cap};
    setrlimit(RLIMIT_AS, &limit);
  }
  int code = 0;
  try {
    std::istringstream in(bytes, std::ios::in | std::ios::binary);
    in.exceptions(std::ios::failbit | std::ios::badbit);
    (void)rw.readNode(in, options);
  } catch (const std::bad_alloc&) {
    code = kOutOfMemory;
  } catch (...) {  // an error the parent's read reports (cut short)
  }
  _exit(code);  // no destructors, no atexit handlers: they belong to the parent
}

}  // namespace

Trial trial_read(const osgDB::ReaderWriter& rw, const std::string& bytes,
                 const osgDB::Options* options) {
  Trial trial;
  int pipe_fd[2];
  if (pipe(pipe_fd) != 0) return trial;
  const uint64_t used = address_space_bytes();
  const uint64_t cap = used == 0 ? 0 : used + 64 * bytes.size() + (uint64_t{1} << 30);
  const pid_t pid = fork();
  if (pid < 0) {
    close(pipe_fd[0]);
    close(pipe_fd[1]);
    return trial;
  }
  if (pid == 0) {
    close(pipe_fd[0]);
    child(rw, bytes, options, cap, pipe_fd[1]);
  }
  close(pipe_fd[1]);
  // The pipe's write end closes when the child ends, however it ends.
  const int timeout_ms = 30000 + static_cast<int>(bytes.size() / 1000);
  pollfd p{pipe_fd[0], POLLIN, 0};
  int ready;
  do {
    ready = poll(&p, 1, timeout_ms);
  } while (ready < 0 && errno == EINTR);
  close(pipe_fd[0]);
  if (ready == 0) kill(pid, SIGKILL);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (ready == 0) {
    trial.outcome = TrialOutcome::TimedOut;
  } else if (WIFSIGNALED(status)) {
    trial.outcome = TrialOutcome::Crashed;
    trial.signal = WTERMSIG(status);
  } else if (WIFEXITED(status) && WEXITSTATUS(status) == kOutOfMemory) {
    trial.outcome = TrialOutcome::OutOfMemory;
  } else if (WIFEXITED(status) && WEXITSTATUS(status) != 0) {
    trial.outcome = TrialOutcome::Failed;
    trial.exit_code = WEXITSTATUS(status);
  } else {
    trial.outcome = TrialOutcome::Survived;
  }
  return trial;
}

std::string signal_name(int signal) {
  const char* name = strsignal(signal);
  return name ? std::string(name) : "signal " + std::to_string(signal);
}

}  // namespace semanticmesh::io::detail
