#pragma once
// How the program shows a job (internal to app): diagnostics and notes on stderr as they
// come, the progress as one live line on a terminal (redrawn a few times a second) or a
// line every few seconds otherwise (a log file, CI), and the closing line on stdout.

#include <mutex>

#include "semanticmesh/pipeline/district_job.hpp"

namespace semanticmesh::app {

class JobPrinter {
 public:
  JobPrinter();
  // Events that print here; `quiet`: diagnostics only (no progress, no notes).
  pipeline::JobEvents events(bool quiet);

 private:
  void progress(const pipeline::ProgressState& s, bool last);
  std::mutex mutex_;    // one line at a time
  bool live_;           // stderr is a terminal
  bool drawn_ = false;  // a live progress line is on screen (cleared before other lines)
};

// "<what> complete: N of M placements fused ..." or "<what> INCOMPLETE: ...", on stdout.
void print_summary(const pipeline::JobSummary& summary);

// The job's exit status: 0 complete, 1 incomplete or not run, 2 a request it refused.
int exit_status(const pipeline::JobSummary& summary);

}  // namespace semanticmesh::app
