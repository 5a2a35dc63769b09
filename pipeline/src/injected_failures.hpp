#pragma once
// A debugging aid (internal to pipeline): SEMANTICMESH_FAIL=stage:name[,stage:name...]
// makes that part of a district run throw where it runs - load:<tile>, split:<tile>,
// fuse:<building>, write:<building>, level:<level of detail, e.g. r0>; with ":oom" after it,
// std::bad_alloc - so that what each flow-graph node does with an exception (a CGAL precondition,
// running out of memory) can be tested and seen. Unset: nothing.

#include <cstdlib>
#include <new>
#include <set>
#include <stdexcept>
#include <string>

namespace semanticmesh::pipeline {

class InjectedFailures {
 public:
  static InjectedFailures from_environment() {
    InjectedFailures f;
    const char* env = std::getenv("SEMANTICMESH_FAIL");
    std::string s = env ? env : "";
    for (size_t start = 0; start < s.size();) {
      const size_t comma = std::min(s.find(',', start), s.size());
      if (comma > start) f.at_.insert(s.substr(start, comma - start));
      start = comma + 1;
    }
    return f;
  }

  // Throws std::runtime_error for "stage:name", std::bad_alloc for "stage:name:oom".
  void maybe_throw(const char* stage, const std::string& name) const {
    if (at_.empty()) return;
    const std::string key = std::string(stage) + ":" + name;
    if (at_.count(key + ":oom")) throw std::bad_alloc();
    if (!at_.count(key)) return;
    throw std::runtime_error(std::string("injected failure (SEMANTICMESH_FAIL) in ") + stage +
                             " of " + name);
  }

 private:
  std::set<std::string> at_;
};

// The message of the exception being handled (inside a catch block).
inline std::string current_exception_message() {
  try {
    throw;
  } catch (const std::bad_alloc&) {
    return "out of memory (std::bad_alloc)";
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "an unknown exception";
  }
}

}  // namespace semanticmesh::pipeline
