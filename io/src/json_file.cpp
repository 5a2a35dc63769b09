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

namespace {

// The strings quote_non_finite_literals writes: a raw NUL cannot be in JSON text, so no
// file holds them unless it escapes one on purpose.
constexpr std::string_view kNonFinite[] = {"NaN", "Infinity", "-Infinity"};
constexpr char kMarker = '\0';

bool is_word_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '.' || c == '+';
}

}  // namespace

int64_t quote_non_finite_literals(std::string_view text, std::string& out) {
  if (text.find("NaN") == std::string_view::npos && text.find("Infinity") == std::string_view::npos)
    return 0;
  std::string changed;
  int64_t first_line = 0;
  bool in_string = false;
  size_t copied = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"') {
      in_string = true;
      continue;
    }
    if (i > 0 && is_word_char(text[i - 1])) continue;
    for (std::string_view word : kNonFinite) {
      const size_t end = i + word.size();
      if (text.substr(i, word.size()) != word || (end < text.size() && is_word_char(text[end])))
        continue;
      if (first_line == 0) first_line = line_at(text, i);
      changed.append(text.substr(copied, i - copied));
      changed += "\"\\u0000";
      changed += word;
      changed += '"';
      copied = end;
      i = end - 1;
      break;
    }
  }
  if (first_line == 0) return 0;
  changed.append(text.substr(copied));
  out = std::move(changed);
  return first_line;
}

std::string describe(const nlohmann::json& value) {
  switch (value.type()) {
    case nlohmann::json::value_t::null:
      return "null";
    case nlohmann::json::value_t::boolean:
      return "a boolean";
    case nlohmann::json::value_t::string: {
      const std::string& s = value.get_ref<const std::string&>();
      if (!s.empty() && s[0] == kMarker) {
        for (std::string_view word : kNonFinite) {
          if (std::string_view(s).substr(1) == word) return std::string(word) + " (not finite)";
        }
      }
      return "a string";
    }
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
