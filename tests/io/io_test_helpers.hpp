#pragma once
// Helpers shared by the io test files.

#include <string>
#include <vector>

#include "semanticmesh/core/diagnostics.hpp"

namespace semanticmesh::io {

// The messages of `d`, in order: tests compare them whole.
inline std::vector<std::string> messages(const Diagnostics& d) {
  std::vector<std::string> out;
  for (const Diagnostic& x : d)
    out.push_back(x.message);
  return out;
}

// A failure test checks which diagnostic it got, not only some words of one:
// testing::has_error / has_warning / each_is (test_support.hpp).

}  // namespace semanticmesh::io
