#pragma once
// What a running job says while it runs, for its caller to print, log or drop: the
// pipeline library prints nothing itself. The callbacks may be called from several of the
// job's threads at once (the caller serialises what it shares); unset ones are skipped.

#include <chrono>
#include <functional>
#include <string>

#include "semanticmesh/core/diagnostics.hpp"

namespace semanticmesh::pipeline {

// The counts of a district job's progress at one moment.
struct ProgressState {
  std::string label;  // "run"
  size_t tiles_done = 0, tiles = 0, buildings_done = 0, buildings = 0;
  size_t components_done = 0, components = 0;
  double seconds = 0;  // since the job's flow graph started
};

struct JobEvents {
  // Each error and warning when it is found (an input's, a write's, a rank's).
  std::function<void(const Diagnostic&)> on_diagnostic;
  // What the job is doing, one line: an MPI run's blocks, say.
  std::function<void(const std::string&)> on_note;
  // The progress every `progress_period`, and once more at the end with `last` set.
  std::function<void(const ProgressState&, bool last)> on_progress;
  std::chrono::milliseconds progress_period{5000};

  void say(const Diagnostic& d) const {
    if (on_diagnostic) on_diagnostic(d);
  }
  void say(const Diagnostics& ds) const {
    for (const Diagnostic& d : ds)
      say(d);
  }
  // An error tied to `file` (empty: to none).
  void error(std::string file, std::string message) const {
    say(Diagnostic{Severity::Error, std::move(file), 0, std::move(message)});
  }
  void note(const std::string& line) const {
    if (on_note) on_note(line);
  }
};

}  // namespace semanticmesh::pipeline
