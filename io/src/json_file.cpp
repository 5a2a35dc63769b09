#include "json_file.hpp"

#include <cmath>

#include "file_bytes.hpp"

namespace semanticmesh::io::detail {

Result<nlohmann::json> read_json_file(const std::filesystem::path& path) {
  Result<std::string> bytes = read_file_bytes(path);
  if (!bytes) return {std::nullopt, std::move(bytes.diagnostics)};
  return parse_json(*bytes, path.string());
}

Result<nlohmann::json> parse_json(std::string_view text, const std::string& file,
                                  const nlohmann::json::parser_callback_t& callback) {
  try {
    return make_result(nlohmann::json::parse(text, callback), {});
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is the 1-based position of the last character read: the offending one.
    const size_t pos = e.byte == 0 ? 0 : e.byte - 1;
    // what() is "[json.exception.parse_error.101] parse error at line 1, column 9: <why>";
    // the line is ours (counted like every other reader's), the why is nlohmann's.
    std::string why = e.what();
    const size_t colon = why.find(": ", why.find("parse error"));
    if (colon != std::string::npos) why.erase(0, colon + 2);
    std::string m = "JSON syntax error: ";
    m += why;
    return make_error<nlohmann::json>(file, line_at(text, pos), std::move(m));
  } catch (const nlohmann::json::exception& e) {
    // Number overflow (1e999, id 406) is thrown without a position; what() quotes the
    // number, which is found in the text to name its line.
    std::string why = e.what();
    const size_t bracket = why.find("] ");
    if (bracket != std::string::npos) why.erase(0, bracket + 2);
    int64_t line = 0;
    const size_t open = why.find('\''), close = why.rfind('\'');
    if (open != std::string::npos && close > open) {
      const size_t at = text.find(std::string_view(why).substr(open + 1, close - open - 1));
      if (at != std::string_view::npos) line = line_at(text, at);
    }
    std::string m = "JSON error: ";
    m += why;
    if (e.id == 406) m += " (numbers must fit in a double)";
    return make_error<nlohmann::json>(file, line, std::move(m));
  }
}

std::string describe(const nlohmann::json& value) {
  switch (value.type()) {
    case nlohmann::json::value_t::null:
      return "null";
    case nlohmann::json::value_t::boolean:
      return "a boolean";
    case nlohmann::json::value_t::string:
      return "a string";
    case nlohmann::json::value_t::object:
      return "an object";
    case nlohmann::json::value_t::array: {
      std::string s = "an array of ";
      s += std::to_string(value.size());
      s += value.size() == 1 ? " value" : " values";
      return s;
    }
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
    case nlohmann::json::value_t::number_float:
      return "a number";
    default:
      return "binary data";
  }
}

bool get_vec3(const nlohmann::json& value, Vec3& out, std::string& problem) {
  if (!value.is_array() || value.size() != 3) {
    problem = "expected an array of 3 numbers, got ";
    problem += describe(value);
    return false;
  }
  for (size_t k = 0; k < 3; ++k) {
    if (!value[k].is_number()) {
      problem = "expected 3 numbers, element " + std::to_string(k) + " is " + describe(value[k]);
      return false;
    }
    out[k] = value[k].get<double>();
    if (!std::isfinite(out[k])) {
      problem = "element " + std::to_string(k) + " is not finite";
      return false;
    }
  }
  return true;
}

std::string dump_json(const nlohmann::ordered_json& value, int indent) {
  return value.dump(indent, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

}  // namespace semanticmesh::io::detail
