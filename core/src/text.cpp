#include "semanticmesh/core/text.hpp"

#include <fast_float/fast_float.h>

#include <charconv>

namespace semanticmesh {

void append_double(std::string& out, double value) {
  char buf[32];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, value);
  out.append(buf, ptr);
}

std::string format_double(double value) {
  std::string s;
  append_double(s, value);
  return s;
}

bool parse_double(std::string_view text, double& value) {
  const char* first = text.data();
  const char* last = first + text.size();
  if (first != last && *first == '+') ++first;
  if (first == last) return false;
  auto [ptr, ec] = fast_float::from_chars(first, last, value);
  return ec == std::errc() && ptr == last;
}

std::string_view trim(std::string_view text) {
  constexpr std::string_view ws = " \t\r\n\f\v";
  const size_t b = text.find_first_not_of(ws);
  if (b == std::string_view::npos) return {};
  const size_t e = text.find_last_not_of(ws);
  return text.substr(b, e - b + 1);
}

std::vector<std::string_view> split(std::string_view text, std::string_view separators) {
  std::vector<std::string_view> parts;
  size_t pos = 0;
  while (pos < text.size()) {
    const size_t b = text.find_first_not_of(separators, pos);
    if (b == std::string_view::npos) break;
    size_t e = text.find_first_of(separators, b);
    if (e == std::string_view::npos) e = text.size();
    parts.push_back(text.substr(b, e - b));
    pos = e;
  }
  return parts;
}

}  // namespace semanticmesh
