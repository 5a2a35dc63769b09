#include <csignal>
#include <exception>
#include <iostream>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "semanticmesh/app/cli.hpp"

int main(int argc, char** argv) {
#if defined(__GLIBC__)
  // Long district runs free big meshes all the time. glibc's default raises its mmap and
  // trim thresholds as it sees large frees and keeps the memory; with fixed thresholds and
  // two arenas the freed pages go back, and peak RSS follows what is really in use
  // (400 buildings: 173 -> 142 MB).
  mallopt(M_TRIM_THRESHOLD, 1 << 20);
  mallopt(M_ARENA_MAX, 2);
#endif
  // A write past the file-size limit (ulimit -f) raises SIGXFSZ, which kills the process
  // with half a file on disk; ignored, the write fails with EFBIG instead, and the writers
  // remove the file and name it, as for a full disk.
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    return semanticmesh::app::run_cli(argc, argv);
  } catch (const std::bad_alloc&) {
    std::cerr << "semanticmesh: error: out of memory\n";
  } catch (const std::exception& e) {
    // Reaching here is a bug: bad input must come back as diagnostics, not exceptions.
    std::cerr << "semanticmesh: internal error: " << e.what() << "\n";
  }
  return 3;
}
