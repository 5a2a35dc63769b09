#pragma once
// Bad data is a value, not an exception: readers and algorithms return a Result<T>
// carrying the diagnostics (file, line, what, what to do) next to the value.
// Thread safety: plain values; no shared state.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace semanticmesh {

enum class Severity { Warning, Error };

// What a warning says was left out of what was read, so a caller can tell "read as it
// is" from "read, but not all of it" without searching the text (an error loses the
// whole value anyway).
enum class Lost { Nothing, Appearance, Geometry };  // Appearance: materials or textures

struct Diagnostic {
  Severity severity = Severity::Error;
  std::string file;  // empty when the problem is not tied to a file
  int64_t line = 0;  // 1-based; 0 when not tied to a line
  std::string message;
  Lost lost = Lost::Nothing;
};

// "file:line: error: message" (the shape compilers use, so editors can jump to it).
std::string format(const Diagnostic& d);

class Diagnostics {
 public:
  void add(Diagnostic d) { items_.push_back(std::move(d)); }
  void error(std::string file, int64_t line, std::string message);
  void warning(std::string file, int64_t line, std::string message, Lost lost = Lost::Nothing);
  void append(const Diagnostics& other);

  bool has_errors() const;
  size_t error_count() const;
  size_t warning_count() const;
  Lost worst_loss() const;  // the most a warning says was lost
  bool empty() const { return items_.empty(); }
  const std::vector<Diagnostic>& items() const { return items_; }
  auto begin() const { return items_.begin(); }
  auto end() const { return items_.end(); }

 private:
  std::vector<Diagnostic> items_;
};

// A value that may be absent because of errors, with everything said while producing it.
// value is set exactly when there was no error (warnings allowed).
template <class T>
struct Result {
  std::optional<T> value;
  Diagnostics diagnostics;

  bool ok() const { return value.has_value(); }
  explicit operator bool() const { return ok(); }
  T& operator*() { return *value; }
  const T& operator*() const { return *value; }
  T* operator->() { return &*value; }
  const T* operator->() const { return &*value; }
};

// Builds a Result from diagnostics and a value: the value is dropped when there are errors.
template <class T>
Result<T> make_result(T&& value, Diagnostics diagnostics) {
  Result<T> r;
  if (!diagnostics.has_errors()) r.value.emplace(std::forward<T>(value));
  r.diagnostics = std::move(diagnostics);
  return r;
}

template <class T>
Result<T> make_error(std::string file, int64_t line, std::string message) {
  Result<T> r;
  r.diagnostics.error(std::move(file), line, std::move(message));
  return r;
}

}  // namespace semanticmesh
