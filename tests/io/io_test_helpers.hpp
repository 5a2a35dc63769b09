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

// True when some message of `d` contains `text`.
inline bool mentions(const Diagnostics& d, const std::string& text) {
  for (const Diagnostic& x : d) {
    if (x.message.find(text) != std::string::npos) return true;
  }
  return false;
}

}  // namespace semanticmesh::io
