#pragma once
// Wall-clock seconds of a step, as the reports give them (steady: not moved by clock
// changes during an overnight run).

#include <chrono>

namespace semanticmesh {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace semanticmesh
