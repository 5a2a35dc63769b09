#pragma once
// JSON files for io's JSON formats (internal to io; nlohmann stays out of public headers).
// Syntax errors become diagnostics with the file and the line, never exceptions.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/vec.hpp"

namespace semanticmesh::io::detail {

// Reads and parses a whole file; a missing file or a syntax error is an error naming the
// file (and, for syntax errors, the line).
Result<nlohmann::json> read_json_file(const std::filesystem::path& path);
// `callback` (nlohmann's parser callback) may consume values as they complete and drop
// them from the tree: how a large file is read without holding all of it as JSON.
Result<nlohmann::json> parse_json(std::string_view text, const std::string& file,
                                  const nlohmann::json::parser_callback_t& callback = nullptr);

// NaN, Infinity and -Infinity outside strings (not JSON, but Python's json writes them)
// become strings parse_json keeps and describe() names, so a reader can say which value
// is not finite instead of failing the whole file. Returns the line of the first one and
// `out` the changed text, or 0 (and `out` untouched) when there is none.
int64_t quote_non_finite_literals(std::string_view text, std::string& out);

// What a value is, for messages: "null", "a string", "an array of 2 values", ...
std::string describe(const nlohmann::json& value);

// Exactly three finite numbers; otherwise false and `problem` says what is wrong.
bool get_vec3(const nlohmann::json& value, Vec3& out, std::string& problem);

// Text of `value`, with invalid UTF-8 replaced by U+FFFD instead of throwing.
std::string dump_json(const nlohmann::ordered_json& value, int indent = -1);

}  // namespace semanticmesh::io::detail
