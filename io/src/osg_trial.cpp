// The caller's side of the trial reads: starting workers, asking them, telling from how
// a worker ended what the file did to it.

#include "osg_trial.hpp"

#include <poll.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <vector>

#include "osg_trial_wire.hpp"

extern char** environ;

namespace semanticmesh::io::detail {
namespace {

// Before main: a program started as a trial worker serves and never reaches its main.
[[maybe_unused]] const bool g_started_as_worker = [] {
  if (const char* fd = std::getenv(kTrialWorkerVariable)) serve_osgb_trials(std::atoi(fd));
  return false;
}();

// A running worker, this process's child. Closing its socket ends it.
class Worker {
 public:
  Worker(int socket_fd, pid_t pid) : socket_(socket_fd), pid_(pid) {}
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;
  ~Worker() { (void)end(false); }

  int socket() const { return socket_; }
  int files_read = 0;

  // Ends the worker (killed first when asked) and gives its wait status.
  int end(bool kill_it) {
    if (pid_ <= 0) return status_;
    if (kill_it) kill(pid_, SIGKILL);
    close(socket_);
    while (waitpid(pid_, &status_, 0) < 0 && errno == EINTR) {
    }
    pid_ = 0;
    return status_;
  }

 private:
  int socket_;
  pid_t pid_;
  int status_ = 0;
};

// How a worker that did not say it was ready ended ("exited with status 1").
std::string how_it_ended(int status) {
  if (WIFSIGNALED(status)) return "ended by " + signal_name(WTERMSIG(status));
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  return "ended";
}

// Whether the worker says it is ready (within 60 s: a loaded machine's start-up).
bool says_ready(int socket_fd) {
  pollfd p{socket_fd, POLLIN, 0};
  int ready;
  do {
    ready = poll(&p, 1, 60000);
  } while (ready < 0 && errno == EINTR);
  uint32_t said = 0;
  return ready > 0 && recv_all(socket_fd, &said, sizeof said) && said == kTrialWorkerReady;
}

// posix_spawn, not fork: glibc's posix_spawn execs at once (clone with CLONE_VFORK).
std::unique_ptr<Worker> spawn_worker(const char* program, std::string& why_not) {
  int ends[2];
  if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, ends) != 0) {
    why_not = std::string("no socket for a trial worker: ") + std::strerror(errno);
    return nullptr;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, ends[1], kTrialWorkerFd);  // clears CLOEXEC
  // Nothing else of ours: a pipe a caller waits to see closed must not live on in it.
  posix_spawn_file_actions_addclosefrom_np(&actions, kTrialWorkerFd + 1);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  sigset_t none, all;
  sigemptyset(&none);
  sigfillset(&all);
  posix_spawnattr_setsigmask(&attributes, &none);
  posix_spawnattr_setsigdefault(&attributes, &all);
  posix_spawnattr_setpgroup(&attributes, 0);  // a Ctrl-C is for the caller to handle
  posix_spawnattr_setflags(&attributes,
                           POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETPGROUP);

  const std::string variable =
      std::string(kTrialWorkerVariable) + "=" + std::to_string(kTrialWorkerFd);
  std::vector<char*> environment;
  const size_t name_length = std::strlen(kTrialWorkerVariable);
  for (char** e = environ; *e; ++e) {
    if (std::strncmp(*e, kTrialWorkerVariable, name_length) != 0 || (*e)[name_length] != '=')
      environment.push_back(*e);
  }
  environment.push_back(const_cast<char*>(variable.c_str()));
  environment.push_back(nullptr);
  char name[] = "semanticmesh-osgb-trial";
  char* arguments[] = {name, nullptr};
  pid_t pid = 0;
  const int spawned =
      posix_spawn(&pid, program, &actions, &attributes, arguments, environment.data());
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&actions);
  close(ends[1]);
  if (spawned != 0) {
    close(ends[0]);
    why_not = std::string("no trial worker could be started (") + program +
              "): " + std::strerror(spawned);
    return nullptr;
  }
  auto worker = std::make_unique<Worker>(ends[0], pid);
  if (says_ready(worker->socket())) return worker;
  why_not = std::string("the trial worker (") + program + ") did not start: it " +
            how_it_ended(worker->end(true));
  return nullptr;
}

// This program again: /proc/self/exe is exactly the running file, even replaced on disk
// since; where that is another program (under valgrind, valgrind's), the path it names.
std::unique_ptr<Worker> start_worker(std::string& why_not) {
  if (std::unique_ptr<Worker> w = spawn_worker("/proc/self/exe", why_not)) return w;
  char path[4096];
  const ssize_t n = readlink("/proc/self/exe", path, sizeof path - 1);
  if (n <= 0) return nullptr;
  path[n] = '\0';
  std::string also_not;
  if (std::unique_ptr<Worker> w = spawn_worker(path, also_not)) return w;
  why_not += "; " + also_not;
  return nullptr;
}

// Idle workers, kept for the next trial of any thread.
std::mutex g_idle_mutex;
std::vector<std::unique_ptr<Worker>> g_idle;

std::unique_ptr<Worker> take_worker(bool fresh, std::string& why_not) {
  if (!fresh) {
    std::lock_guard<std::mutex> lock(g_idle_mutex);
    if (!g_idle.empty()) {
      std::unique_ptr<Worker> w = std::move(g_idle.back());
      g_idle.pop_back();
      return w;
    }
  }
  return start_worker(why_not);
}

void give_back(std::unique_ptr<Worker> w) {
  std::lock_guard<std::mutex> lock(g_idle_mutex);
  g_idle.push_back(std::move(w));
}

enum class Asked { Answered, Unreachable, Ended };

struct Ask {
  Asked asked = Asked::Ended;
  Trial trial;
  bool reusable = false;
};

Ask ask(Worker& w, const std::string& bytes, const std::string& folder, int timeout_ms) {
  Ask a;
  const uint64_t folder_size = folder.size(), bytes_size = bytes.size();
  const int fd = w.socket();
  if (!send_all(fd, &folder_size, sizeof folder_size) ||
      !send_all(fd, folder.data(), folder.size()) ||
      !send_all(fd, &bytes_size, sizeof bytes_size) || !send_all(fd, bytes.data(), bytes.size())) {
    // Gone before it had read the request (retired, or killed from outside): it reads
    // the whole request before it parses, so this is never the file's doing.
    (void)w.end(false);
    a.asked = Asked::Unreachable;
    return a;
  }
  pollfd p{fd, POLLIN, 0};
  int ready;
  do {
    ready = poll(&p, 1, timeout_ms);
  } while (ready < 0 && errno == EINTR);
  TrialAnswer answer{};
  if (ready > 0 && recv_all(fd, &answer, sizeof answer)) {
    a.asked = Asked::Answered;
    a.trial.outcome = answer.verdict == WorkerVerdict::OutOfMemory ? TrialOutcome::OutOfMemory
                                                                   : TrialOutcome::Survived;
    a.reusable = answer.retiring == 0;
    return a;
  }
  if (ready == 0) {
    (void)w.end(true);
    a.trial.outcome = TrialOutcome::TimedOut;
    return a;
  }
  const int status = w.end(false);
  if (WIFSIGNALED(status)) {
    a.trial.outcome = TrialOutcome::Crashed;
    a.trial.signal = WTERMSIG(status);
  } else {
    a.trial.outcome = TrialOutcome::Failed;  // a sanitizer's abort, say
    a.trial.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  return a;
}

}  // namespace

Trial trial_read(const std::string& bytes, const std::filesystem::path& base_dir) {
  const int timeout_ms = 30000 + static_cast<int>(bytes.size() / 1000);
  const std::string folder = base_dir.string();
  bool fresh = false;
  for (int unreachable = 0; unreachable < 8;) {
    Trial not_run;
    std::unique_ptr<Worker> w = take_worker(fresh, not_run.not_run_because);
    if (!w) return not_run;
    const bool read_others = w->files_read > 0;
    Ask a = ask(*w, bytes, folder, timeout_ms);
    if (a.asked == Asked::Unreachable) {  // an idle worker that had ended: another one
      ++unreachable;
      continue;
    }
    ++w->files_read;
    if (a.reusable) give_back(std::move(w));
    if (a.trial.outcome == TrialOutcome::Survived || !read_others) return a.trial;
    fresh = true;  // what an earlier file left in the worker could have done it
  }
  Trial not_run;
  not_run.not_run_because = "the trial workers end as soon as they are asked";
  return not_run;
}

std::string signal_name(int signal) {
  const char* name = strsignal(signal);
  return name ? std::string(name) : "signal " + std::to_string(signal);
}

}  // namespace semanticmesh::io::detail
