// A trial worker: this program again, started by trial_read, serving before main. It
// reads each file it is sent as the real read does and answers that the read returned;
// a crash or a hang is seen, and answered for, by the caller.

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <new>
#include <sstream>
#include <string>

#include "osg_setup.hpp"
#include "osg_trial.hpp"
#include "osg_trial_wire.hpp"

namespace semanticmesh::io::detail {
namespace {

// The process's address space now (bytes), from /proc/self/statm; 0 when unknown.
uint64_t address_space_bytes() {
  std::ifstream statm("/proc/self/statm");
  uint64_t pages = 0;
  if (!(statm >> pages)) return 0;
  return pages * static_cast<uint64_t>(sysconf(_SC_PAGESIZE));
}

bool receive_string(int fd, std::string& s) {
  uint64_t size = 0;
  if (!recv_all(fd, &size, sizeof size) || size > (uint64_t{1} << 40)) return false;
  s.resize(size);
  return recv_all(fd, s.data(), size);
}

// Soft limits for one trial (0: none), under the hard limits the worker was given.
void limit(int resource, uint64_t soft) {
  rlimit l{};
  if (getrlimit(resource, &l) != 0) return;
  l.rlim_cur = soft == 0 ? l.rlim_max : std::min<rlim_t>(soft, l.rlim_max);
  setrlimit(resource, &l);
}

uint64_t cpu_seconds_used() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<uint64_t>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1;
}

WorkerVerdict read_as_the_reader_does(osgDB::ReaderWriter* rw, const std::string& bytes,
                                      const std::string& folder) {
  try {
    osg::ref_ptr<ExternalImageReader> images = new ExternalImageReader(folder);
    osg::ref_ptr<osgDB::Options> options = osgb_read_options(folder, images.get());
    std::istringstream in(bytes, std::ios::in | std::ios::binary);
    in.exceptions(std::ios::failbit | std::ios::badbit);
    if (rw) (void)rw->readNode(in, options.get());
  } catch (const std::bad_alloc&) {
    return WorkerVerdict::OutOfMemory;
  } catch (...) {  // an error the real read reports (cut short)
  }
  return WorkerVerdict::Read;
}

}  // namespace

void serve_osgb_trials(int socket_fd) {
  unsetenv(kTrialWorkerVariable);
  // A crash is the answer, told by the signal: a sanitizer's handlers would make it an
  // exit status and a report.
  for (const int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT})
    std::signal(sig, SIG_DFL);
  std::signal(SIGPIPE, SIG_IGN);
  take_over_osg_notify();  // a worker prints nothing
  preload_osg_plugins();
  osgDB::ReaderWriter* rw = osgb_reader_writer();
  // OSG leaks what a corrupt read had allocated: a worker that grew this much retires.
  const uint64_t start = address_space_bytes();
  if (!send_all(socket_fd, &kTrialWorkerReady, sizeof kTrialWorkerReady)) _exit(0);
  for (;;) {
    std::string folder, bytes;
    if (!receive_string(socket_fd, folder) || !receive_string(socket_fd, bytes))
      _exit(0);  // the caller has ended
    const uint64_t used = address_space_bytes();
    limit(RLIMIT_AS, used == 0 ? 0 : used + 64 * bytes.size() + (uint64_t{1} << 30));
    // The caller kills a trial after 30 s + 1 s per MB of wall time; should the caller be
    // gone (killed itself), this ends a trial that loops, in twice that of CPU time.
    limit(RLIMIT_CPU, cpu_seconds_used() + 2 * (30 + bytes.size() / 1000000) + 10);
    TrialAnswer answer{read_as_the_reader_does(rw, bytes, folder), 0};
    limit(RLIMIT_AS, 0);
    limit(RLIMIT_CPU, 0);
    if (address_space_bytes() > start + (uint64_t{1} << 30)) answer.retiring = 1;
    if (!send_all(socket_fd, &answer, sizeof answer) || answer.retiring) _exit(0);
  }
}

}  // namespace semanticmesh::io::detail
