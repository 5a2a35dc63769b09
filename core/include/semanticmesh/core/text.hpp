#pragma once
// Small text helpers shared by every reader and writer: shortest round-trip number
// formatting (std::to_chars) and strict number parsing (fast_float), so what is written
// reads back bit-exact.

#include <string>
#include <string_view>
#include <vector>

namespace semanticmesh {

// Appends the shortest decimal that reads back to exactly `value` (no locale).
void append_double(std::string& out, double value);
std::string format_double(double value);

// Parses the whole of `text` as a double (a leading '+' allowed). False when any
// character is left over or nothing is a number. nan/inf parse (callers check finiteness).
bool parse_double(std::string_view text, double& value);

std::string_view trim(std::string_view text);
// Splits on any run of the given separator characters; empty pieces are dropped.
std::vector<std::string_view> split(std::string_view text, std::string_view separators);

}  // namespace semanticmesh
