#pragma once
// The lexical layer of OBJ (internal to io), shared by the full reader and the bounds
// scan so both split lines, skip blanks and read `v` lines the same way: a file the
// scan accepts reads the same with read_obj, and errors use the same words.

#include <fast_float/fast_float.h>

#include <cmath>
#include <cstring>
#include <string>
#include <string_view>

#include "semanticmesh/core/vec.hpp"

namespace semanticmesh::io::detail {

inline bool is_obj_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

inline const char* skip_obj_space(const char* p, const char* end) {
  while (p < end && is_obj_space(*p))
    ++p;
  return p;
}

// Calls on_line(begin, end, unterminated) for every line of `text` in order, after a
// UTF-8 BOM. "\n", "\r\n" and a lone "\r" (old Mac files, or a mixed file) end a line;
// `unterminated` is true for a last line with no line end.
template <class OnLine>
void for_each_obj_line(std::string_view text, OnLine&& on_line) {
  const char* p = text.data();
  const char* end = p + text.size();
  if (text.size() >= 3 && std::memcmp(p, "\xEF\xBB\xBF", 3) == 0) p += 3;
  while (p < end) {
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', static_cast<size_t>(end - p)));
    const char* next = eol ? eol + 1 : end;
    if (!eol) eol = end;
    if (const void* cr = std::memchr(p, '\r', static_cast<size_t>(eol - p))) {
      const char* c = static_cast<const char*>(cr);
      if (c + 1 < eol) {
        eol = c;
        next = c + 1;
      }
    }
    on_line(p, eol, next == end && eol == end);
    p = next;
  }
}

// Reads up to `max` numbers; returns how many were read, or -1 on a malformed token.
inline int read_obj_numbers(const char*& p, const char* end, double* out, int max) {
  int n = 0;
  while (true) {
    p = skip_obj_space(p, end);
    if (p == end) return n;
    if (n == max) return n;  // more values than wanted: caller decides
    const char* start = p;
    if (*start == '+') ++start;
    auto [ptr, ec] = fast_float::from_chars(start, end, out[n]);
    if (ec != std::errc() || (ptr < end && !is_obj_space(*ptr))) return -1;
    p = ptr;
    ++n;
  }
}

// The values of a `v` line after its keyword.
struct ObjVertex {
  enum class Status { Ok, Malformed, TooFew, NonFinite };
  Status status = Status::Ok;
  int count = 0;       // coordinates read (up to 3); -1 when a token is not a number
  Vec3 xyz{0, 0, 0};   // set unless Malformed or TooFew
  bool extra = false;  // values after z (w or a colour), which are ignored
};

inline ObjVertex read_obj_vertex(const char* p, const char* end) {
  ObjVertex v;
  double c[3];
  v.count = read_obj_numbers(p, end, c, 3);
  if (v.count < 3) {
    v.status = v.count < 0 ? ObjVertex::Status::Malformed : ObjVertex::Status::TooFew;
    return v;
  }
  v.xyz = {c[0], c[1], c[2]};
  if (!std::isfinite(c[0]) || !std::isfinite(c[1]) || !std::isfinite(c[2]))
    v.status = ObjVertex::Status::NonFinite;
  v.extra = skip_obj_space(p, end) != end;
  return v;
}

// What is wrong with a vertex that is not Ok; `number` is its 1-based vertex index.
inline std::string obj_vertex_problem(const ObjVertex& v, size_t number) {
  switch (v.status) {
    case ObjVertex::Status::Malformed:
      return "malformed number in vertex ('v x y z')";
    case ObjVertex::Status::TooFew:
      return "vertex has " + std::to_string(v.count) + " coordinates, expected 3";
    case ObjVertex::Status::NonFinite:
      return "vertex " + std::to_string(number) + " has a non-finite coordinate (NaN or infinity)";
    case ObjVertex::Status::Ok:
      break;
  }
  return {};
}

}  // namespace semanticmesh::io::detail
