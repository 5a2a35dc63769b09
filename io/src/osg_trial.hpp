#pragma once
// A trial read of OSGB bytes in another process (internal to io, for osg_file.cpp).
// OpenSceneGraph's osgb parser crashes on some corrupt files (a null primitive set it
// then dereferences, in Geometry::setPrimitiveSetList), and a corrupt size can make it
// allocate or loop without end: in another process, that is an error about the file
// instead of the end of a district run. Nothing comes back but how the read ended.
//
// The trials run in worker processes: this program again, started with posix_spawn (safe
// from any thread, unlike fork: a fork of a threaded process copies locks other threads
// hold - under AddressSanitizer the forked children of a two-thread run hung on its
// allocator's). A worker reads one file after another, one per caller thread at a time;
// a worker that crashed, hung or ran out of memory is replaced. A file that fails in a
// worker that had read others before is tried again in a new one, so that what an
// earlier file did to the worker is never held against this one. Workers end when this
// process does (their socket closes).

#include <filesystem>
#include <string>

namespace semanticmesh::io::detail {

enum class TrialOutcome { Survived, Crashed, Failed, TimedOut, OutOfMemory, NotRun };

struct Trial {
  TrialOutcome outcome = TrialOutcome::NotRun;
  int signal = 0;               // what ended the worker, when it crashed
  int exit_code = 0;            // its exit status, when it failed otherwise (a sanitizer's abort)
  std::string not_run_because;  // when NotRun: the worker could not be started
};

// Reads `bytes` (an .osgb file whose external images lie in `base_dir`) in a worker, with
// the same options as the real read. Thread safe; trials of several threads run at once.
// The worker's address space is capped at what it uses plus 64 times the file plus
// 1 GiB, and it is killed after 30 s + 1 s per MB. NotRun when no worker can be started;
// the caller reads in-process then.
Trial trial_read(const std::string& bytes, const std::filesystem::path& base_dir);

// "Segmentation fault" for SIGSEGV...
std::string signal_name(int signal);

// The environment variable that makes a program a trial worker (its value: the worker's
// socket), and the worker: run from a static initialiser of osg_trial.cpp, so before
// main, in any program that links the OSGB reader. Does not return.
inline constexpr const char* kTrialWorkerVariable = "SEMANTICMESH_OSGB_TRIAL_WORKER";
[[noreturn]] void serve_osgb_trials(int socket_fd);

}  // namespace semanticmesh::io::detail
