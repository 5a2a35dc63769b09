#include "job_printer.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>

#include "semanticmesh/app/cli.hpp"

namespace semanticmesh::app {

namespace {

std::string progress_line(const pipeline::ProgressState& s) {
  const size_t done = s.components_done;
  const double rate = s.seconds > 0 ? static_cast<double>(done) / s.seconds : 0.0;
  char buf[256];
  int n = std::snprintf(buf, sizeof buf,
                        "%s: tiles %zu/%zu, buildings %zu/%zu, components %zu/%zu (%.0f/s), %.0f s",
                        s.label.c_str(), s.tiles_done, s.tiles, s.buildings_done, s.buildings, done,
                        s.components, rate, s.seconds);
  if (rate > 0 && done < s.components && n > 0 && static_cast<size_t>(n) < sizeof buf) {
    std::snprintf(buf + n, sizeof buf - static_cast<size_t>(n), ", ETA %.0f s",
                  std::ceil(static_cast<double>(s.components - done) / rate));
  }
  return buf;
}

}  // namespace

JobPrinter::JobPrinter() : live_(isatty(STDERR_FILENO) != 0) {}

pipeline::JobEvents JobPrinter::events(bool quiet) {
  pipeline::JobEvents e;
  e.on_diagnostic = [this](const Diagnostic& d) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::fprintf(stderr, "%s%s\n", drawn_ ? "\r\033[K" : "", format(d).c_str());
    drawn_ = false;
  };
  if (quiet) return e;
  e.on_note = [this](const std::string& line) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::fprintf(stderr, "%s%s\n", drawn_ ? "\r\033[K" : "", line.c_str());
    drawn_ = false;
  };
  e.on_progress = [this](const pipeline::ProgressState& s, bool last) { progress(s, last); };
  e.progress_period = live_ ? std::chrono::milliseconds(250) : std::chrono::milliseconds(5000);
  return e;
}

void JobPrinter::progress(const pipeline::ProgressState& s, bool last) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string line = progress_line(s);
  if (live_ && !last) {
    std::fprintf(stderr, "\r\033[K%s", line.c_str());
    drawn_ = true;
  } else {
    std::fprintf(stderr, "%s%s\n", live_ ? "\r\033[K" : "", line.c_str());
    drawn_ = false;
  }
}

void print_summary(const pipeline::JobSummary& s) {
  const bool complete = s.status == pipeline::JobStatus::Complete;
  std::cout << s.what << (complete ? " complete: " : " INCOMPLETE: ") << s.fused << " of "
            << s.placements << " placements fused (" << s.rejected << " rejected, " << s.failed
            << " failed) on " << s.buildings << " buildings; " << s.tiles_not_read_whole
            << " tiles not read whole; ";
  if (s.unwritten_buildings + s.unwritten_tiles > 0) {
    std::cout << s.unwritten_buildings << " buildings and " << s.unwritten_tiles
              << " tiles not written (see the errors above; --resume writes them); ";
  }
  if (s.report_written)
    std::cout << "report in " << s.report.string() << "\n";
  else
    std::cout << "report.json and components.csv could not be written\n";
}

int exit_status(const pipeline::JobSummary& s) {
  switch (s.status) {
    case pipeline::JobStatus::Complete:
      return kExitOk;
    case pipeline::JobStatus::BadRequest:
      return kExitUsageError;
    case pipeline::JobStatus::Incomplete:
    case pipeline::JobStatus::NotRun:
      break;
  }
  return kExitInputError;
}

}  // namespace semanticmesh::app
