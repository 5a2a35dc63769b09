// PLY by our own reader, OFF through CGAL's. CGAL's PLY reader trusts the file: a property
// before any element (found by tests/fuzz), a position declared as an integer or a face
// list claiming 4 billion entries crash it or exhaust memory. So the PLY header is parsed
// and checked here, with line numbers, and the body read against it, every list bounded
// by the bytes left. CGAL says only "false" when an OFF file is bad, so its first word is
// checked first. Neither format's body says whether face indices are in range: that, and
// finiteness, are checked after.

#include "semanticmesh/io/ply_off.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/OFF.h>
#include <fast_float/fast_float.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <optional>

#include "file_bytes.hpp"
#include "polygon_triangulation.hpp"
#include "semanticmesh/core/text.hpp"

namespace semanticmesh::io {

namespace fs = std::filesystem;

namespace {

using Polygon = std::vector<int64_t>;

// A message from its pieces, appended in order ("literal" + std::string trips GCC 12's
// -Wrestrict).
template <class... Pieces>
std::string cat(const Pieces&... pieces) {
  std::string s;
  (s += ... += pieces);
  return s;
}

// Finiteness and index checks, then triangulation, into a soup.
Result<MeshSoup> to_soup(std::vector<Vec3> points, const std::vector<Polygon>& polygons,
                         const std::string& name, Diagnostics diags) {
  for (size_t i = 0; i < points.size() && diags.error_count() <= 20; ++i) {
    const Vec3& p = points[i];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
      diags.error(name, 0,
                  "vertex " + std::to_string(i) + " has a non-finite coordinate (NaN or infinity)");
    }
  }
  MeshSoup soup;
  soup.positions = std::move(points);
  const auto n = static_cast<int64_t>(soup.positions.size());
  std::vector<Vec3> corners;
  std::vector<std::array<int, 3>> ears;
  for (size_t f = 0; f < polygons.size() && diags.error_count() <= 20; ++f) {
    const Polygon& poly = polygons[f];
    bool ok = poly.size() >= 3;
    if (!ok)
      diags.error(name, 0,
                  "face " + std::to_string(f) + " has " + std::to_string(poly.size()) +
                      " corners, expected at least 3");
    for (const int64_t v : poly) {
      if (ok && (v < 0 || v >= n)) {
        diags.error(name, 0,
                    "face " + std::to_string(f) + " uses vertex " + std::to_string(v) +
                        ", but there are only " + std::to_string(n));
        ok = false;
      }
    }
    if (!ok) continue;
    corners.clear();
    for (const int64_t v : poly)
      corners.push_back(soup.positions[static_cast<size_t>(v)]);
    detail::triangulate_polygon(corners, ears);
    for (const auto& t : ears) {
      soup.add_triangle({static_cast<int32_t>(poly[t[0]]), static_cast<int32_t>(poly[t[1]]),
                         static_cast<int32_t>(poly[t[2]])});
    }
  }
  return make_result(std::move(soup), std::move(diags));
}

// ---- PLY header

enum class PlyFormat { Ascii, BinaryLittleEndian, BinaryBigEndian };
enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

struct PlyTypeName {
  std::string_view name, sized_name;
  PlyType type;
};
constexpr PlyTypeName kPlyTypes[] = {
    {"char", "int8", PlyType::Int8},        {"uchar", "uint8", PlyType::UInt8},
    {"short", "int16", PlyType::Int16},     {"ushort", "uint16", PlyType::UInt16},
    {"int", "int32", PlyType::Int32},       {"uint", "uint32", PlyType::UInt32},
    {"float", "float32", PlyType::Float32}, {"double", "float64", PlyType::Float64}};

std::optional<PlyType> ply_type(std::string_view name) {
  for (const PlyTypeName& t : kPlyTypes) {
    if (name == t.name || name == t.sized_name) return t.type;
  }
  return std::nullopt;
}

std::string_view type_name(PlyType type) {
  for (const PlyTypeName& t : kPlyTypes) {
    if (t.type == type) return t.name;
  }
  return "?";
}

size_t size_of(PlyType t) {
  switch (t) {
    case PlyType::Int8:
    case PlyType::UInt8:
      return 1;
    case PlyType::Int16:
    case PlyType::UInt16:
      return 2;
    case PlyType::Int32:
    case PlyType::UInt32:
    case PlyType::Float32:
      return 4;
    case PlyType::Float64:
      break;
  }
  return 8;
}

bool is_integer(PlyType t) {
  return t != PlyType::Float32 && t != PlyType::Float64;
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::Float32;    // of the value, or of a list's entries
  std::optional<PlyType> count_type;  // set for a list: the type of its length
};

struct PlyElement {
  std::string name;
  int64_t count = 0;
  int64_t line = 0;
  std::vector<PlyProperty> properties;

  int find(std::string_view property) const {
    for (size_t i = 0; i < properties.size(); ++i) {
      if (properties[i].name == property) return static_cast<int>(i);
    }
    return -1;
  }
};

struct PlyHeader {
  PlyFormat format = PlyFormat::Ascii;
  std::vector<PlyElement> elements;
  size_t body = 0;             // byte offset of the body
  int64_t body_line = 0;       // the body's first line (ascii)
  int vertex = -1, face = -1;  // which elements they are
  int xyz[3] = {-1, -1, -1};   // the vertex element's position properties
  int indices = -1;            // the face element's index list
};

bool is_vertex_element(std::string_view e) {
  return e == "vertex" || e == "vertices";
}
bool is_face_element(std::string_view e) {
  return e == "face" || e == "faces";
}

// One "property ..." line of element `e`; errors name the line.
void parse_property(const std::vector<std::string_view>& tok, PlyElement& e,
                    const std::string& name, int64_t line_no, Diagnostics& diags) {
  PlyProperty p;
  std::string_view type;
  if (tok.size() == 3 && tok[1] != "list") {
    type = tok[1];
  } else if (tok.size() == 5 && tok[1] == "list") {
    const std::optional<PlyType> count = ply_type(tok[2]);
    if (!count || !is_integer(*count)) {
      diags.error(name, line_no,
                  cat("the length of list '", tok[4].substr(0, 32),
                      "' must have an integer type (uchar, ushort, uint, ...), not '",
                      tok[2].substr(0, 32), "'"));
      return;
    }
    p.count_type = count;
    type = tok[3];
  } else {
    diags.error(name, line_no,
                "malformed property line (expected 'property <type> <name>' or 'property list "
                "<length type> <type> <name>')");
    return;
  }
  const std::optional<PlyType> t = ply_type(type);
  if (!t) {
    diags.error(name, line_no,
                cat("unknown property type '", type.substr(0, 32),
                    "' (expected char, uchar, short, ushort, int, uint, float or double, or "
                    "int8 ... float64)"));
    return;
  }
  p.type = *t;
  p.name = std::string(tok.back());
  if (e.find(p.name) >= 0) {
    diags.error(name, line_no,
                cat("property '", p.name.substr(0, 32), "' is declared twice in element '",
                    e.name.substr(0, 32), "'"));
    return;
  }
  const std::string_view n = p.name;
  if (is_vertex_element(e.name) &&
      (n == "s" || n == "t" || n == "u" || n == "v" || n == "texture_u" || n == "texture_v" ||
       n == "red" || n == "nx")) {
    diags.warning(name, line_no,
                  "vertex property '" + p.name + "' is not read (positions and faces only)");
  } else if (is_face_element(e.name) && n == "texcoord") {
    diags.warning(name, line_no, "face texture coordinates are not read from PLY");
  }
  e.properties.push_back(std::move(p));
}

// What the header must hold for the body to be read: positions, face indices.
void check_ply_elements(PlyHeader& h, const std::string& name, int64_t last_line,
                        Diagnostics& diags) {
  if (h.vertex < 0) {
    diags.error(name, last_line, "PLY header declares no vertex element");
    return;
  }
  const PlyElement& v = h.elements[static_cast<size_t>(h.vertex)];
  // A position without z would be read from the wrong numbers (or as 0): not a guess we make.
  std::string missing;
  for (int k = 0; k < 3; ++k) {
    const char* c = k == 0 ? "x" : k == 1 ? "y" : "z";
    h.xyz[k] = v.find(c);
    if (h.xyz[k] < 0) {
      if (!missing.empty()) missing += ", ";
      missing += c;
    } else if (v.properties[static_cast<size_t>(h.xyz[k])].count_type) {
      diags.error(name, v.line,
                  std::string("vertex property ") + c + " is a list, expected a number");
    }
  }
  if (!missing.empty()) {
    diags.error(name, v.line,
                "the vertex element has no property " + missing +
                    " (a position needs x, y and z): fix the header or re-export the mesh");
  }
  if (h.face < 0) return;
  const PlyElement& f = h.elements[static_cast<size_t>(h.face)];
  h.indices = f.find("vertex_indices");
  if (h.indices < 0) h.indices = f.find("vertex_index");
  if (h.indices < 0) {
    if (f.count > 0) {
      diags.error(name, f.line,
                  "the face element has no property vertex_indices (or vertex_index): the faces "
                  "cannot be read");
    }
    return;
  }
  const PlyProperty& p = f.properties[static_cast<size_t>(h.indices)];
  if (!p.count_type || !is_integer(p.type)) {
    diags.error(name, f.line,
                cat("face property ", p.name,
                    " must be a list of integers (e.g. 'property list uchar int ", p.name, "')"));
  }
}

// Reads and checks the header; false (with diagnostics naming lines) when the body cannot
// be read by it.
bool parse_ply_header(std::string_view bytes, const std::string& name, PlyHeader& h,
                      Diagnostics& diags) {
  int64_t line_no = 0;
  size_t pos = 0;
  bool format_seen = false, ended = false;
  bool in_bad_element = false;  // properties after a malformed element line are not judged
  while (line_no < 10000 && pos < bytes.size()) {
    const size_t eol = bytes.find('\n', pos);
    const size_t next = eol == std::string_view::npos ? bytes.size() : eol + 1;
    const std::string_view l = trim(bytes.substr(pos, next - pos));
    pos = next;
    ++line_no;
    const std::vector<std::string_view> tok = split(l, " \t\r\f\v");
    if (line_no == 1) {
      if (l != "ply") {
        diags.error(name, 1, "not a PLY file: the first line must be 'ply'");
        return false;
      }
      continue;
    }
    if (tok.empty() || tok[0] == "comment" || tok[0] == "obj_info") continue;
    if (tok[0] == "end_header") {
      ended = true;
      h.body = pos;
      h.body_line = line_no + 1;
      break;
    }
    if (tok[0] == "format") {
      format_seen = true;
      if (tok.size() == 3 && tok[1] == "ascii") {
        h.format = PlyFormat::Ascii;
      } else if (tok.size() == 3 && tok[1] == "binary_little_endian") {
        h.format = PlyFormat::BinaryLittleEndian;
      } else if (tok.size() == 3 && tok[1] == "binary_big_endian") {
        h.format = PlyFormat::BinaryBigEndian;
      } else {
        diags.error(name, line_no,
                    "unknown PLY format line '" + std::string(l.substr(0, 60)) +
                        "' (expected 'format ascii|binary_little_endian|binary_big_endian 1.0')");
      }
    } else if (tok[0] == "element") {
      PlyElement e;
      const std::string_view count = tok.size() == 3 ? tok[2] : std::string_view{};
      const char* end = count.data() + count.size();
      const auto [ptr, ec] = std::from_chars(count.data(), end, e.count);
      in_bad_element = true;
      if (count.empty() || ptr != end || e.count < 0 ||
          (ec != std::errc() && ec != std::errc::result_out_of_range)) {
        diags.error(name, line_no, "malformed element line (expected 'element <name> <count>')");
        continue;
      }
      if (ec == std::errc::result_out_of_range) {
        diags.error(name, line_no, cat("element count ", count.substr(0, 32), " is too large"));
        continue;
      }
      e.name = std::string(tok[1]);
      e.line = line_no;
      int* slot = is_vertex_element(e.name) ? &h.vertex
                  : is_face_element(e.name) ? &h.face
                                            : nullptr;
      if (slot && *slot >= 0) {
        diags.error(name, line_no,
                    cat("a second ", e.name, " element (the first is at line ",
                        std::to_string(h.elements[static_cast<size_t>(*slot)].line), ")"));
        continue;
      }
      if (slot) *slot = static_cast<int>(h.elements.size());
      h.elements.push_back(std::move(e));
      in_bad_element = false;
    } else if (tok[0] == "property") {
      if (h.elements.empty() && !in_bad_element) {
        diags.error(name, line_no,
                    "property line before any element line (a property belongs to the element "
                    "declared above it)");
      } else if (!in_bad_element) {
        parse_property(tok, h.elements.back(), name, line_no, diags);
      }
    } else {
      diags.error(name, line_no,
                  "unknown PLY header statement '" + std::string(tok[0].substr(0, 32)) + "'");
    }
  }
  if (diags.has_errors()) return false;
  if (!format_seen) diags.error(name, 2, "PLY header has no 'format' line");
  if (!ended)
    diags.error(name, line_no, "PLY header never ends (no 'end_header' line): truncated?");
  if (!diags.has_errors()) check_ply_elements(h, name, line_no, diags);
  return !diags.has_errors();
}

// ---- PLY body

// Reads the body's values one at a time, as doubles (every PLY type fits one exactly).
class PlyBody {
 public:
  PlyBody(std::string_view bytes, const PlyHeader& h)
      : bytes_(bytes), pos_(h.body), line_(h.body_line), format_(h.format) {}

  size_t bytes_left() const { return bytes_.size() - pos_; }
  bool ascii() const { return format_ == PlyFormat::Ascii; }
  int64_t line() const { return line_; }
  size_t offset() const { return pos_; }

  // False at the end of the data (`malformed` stays empty) or, in ASCII, on a token that
  // is not a number of that type (`malformed` names it).
  bool read(PlyType type, double& out, std::string& malformed) {
    return ascii() ? read_ascii(type, out, malformed) : read_binary(type, out);
  }

 private:
  bool read_binary(PlyType type, double& out) {
    const size_t n = size_of(type);
    if (bytes_left() < n) return false;
    unsigned char b[8];
    std::memcpy(b, bytes_.data() + pos_, n);
    pos_ += n;
    const bool little = format_ == PlyFormat::BinaryLittleEndian;
    if (little != (std::endian::native == std::endian::little)) std::reverse(b, b + n);
    out = decode(type, b);
    return true;
  }

  template <class T>
  static double as(const unsigned char* b) {
    T v;
    std::memcpy(&v, b, sizeof v);
    return static_cast<double>(v);
  }
  static double decode(PlyType type, const unsigned char* b) {
    switch (type) {
      case PlyType::Int8:
        return as<int8_t>(b);
      case PlyType::UInt8:
        return as<uint8_t>(b);
      case PlyType::Int16:
        return as<int16_t>(b);
      case PlyType::UInt16:
        return as<uint16_t>(b);
      case PlyType::Int32:
        return as<int32_t>(b);
      case PlyType::UInt32:
        return as<uint32_t>(b);
      case PlyType::Float32:
        return as<float>(b);
      case PlyType::Float64:
        break;
    }
    return as<double>(b);
  }

  static bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
  }

  bool read_ascii(PlyType type, double& out, std::string& malformed) {
    while (pos_ < bytes_.size() && is_space(bytes_[pos_])) {
      if (bytes_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ == bytes_.size()) return false;
    size_t end = pos_;
    while (end < bytes_.size() && !is_space(bytes_[end]))
      ++end;
    const std::string_view token = bytes_.substr(pos_, end - pos_);
    pos_ = end;
    const char* first = token.data() + (token[0] == '+' ? 1 : 0);
    const char* last = token.data() + token.size();
    bool ok = false;
    if (type == PlyType::Float32) {
      float f = 0;
      const auto [ptr, ec] = fast_float::from_chars(first, last, f);
      ok = ec == std::errc() && ptr == last;
      out = f;
    } else if (type == PlyType::Float64) {
      const auto [ptr, ec] = fast_float::from_chars(first, last, out);
      ok = ec == std::errc() && ptr == last;
    } else {
      int64_t v = 0;
      const auto [ptr, ec] = std::from_chars(first, last, v);
      ok = ec == std::errc() && ptr == last && in_range(type, v);
      out = static_cast<double>(v);
    }
    if (!ok) {
      malformed = "'";
      malformed += token.substr(0, 32);
      malformed += "' is not ";
      malformed += is_integer(type) ? "an integer of type " : "a number of type ";
      malformed += type_name(type);
    }
    return ok;
  }

  static bool in_range(PlyType type, int64_t v) {
    const int64_t bits = static_cast<int64_t>(8 * size_of(type));
    const bool is_signed =
        type == PlyType::Int8 || type == PlyType::Int16 || type == PlyType::Int32;
    if (is_signed) return v >= -(int64_t{1} << (bits - 1)) && v < (int64_t{1} << (bits - 1));
    return v >= 0 && v < (int64_t{1} << bits);
  }

  std::string_view bytes_;
  size_t pos_;
  int64_t line_;
  PlyFormat format_;
};

// Every element's items in order; positions and face index lists kept, the rest skipped.
Result<MeshSoup> parse_ply_body(std::string_view bytes, const PlyHeader& h, const std::string& name,
                                Diagnostics diags) {
  PlyBody body(bytes, h);
  std::vector<Vec3> points;
  std::vector<Polygon> polygons;
  std::string malformed;
  auto fail = [&](const PlyElement& e, int64_t item, const PlyProperty& p,
                  std::string_view detail) -> Result<MeshSoup> {
    if (!malformed.empty()) {
      std::string m = e.name + " " + std::to_string(item) + ", property " + p.name + ": ";
      m += malformed;
      if (!body.ascii()) m += cat(" (at byte ", std::to_string(body.offset()), ")");
      diags.error(name, body.ascii() ? body.line() : 0, std::move(m));
      return {std::nullopt, std::move(diags)};
    }
    const int64_t faces = h.face >= 0 ? h.elements[static_cast<size_t>(h.face)].count : 0;
    std::string m = "the body does not match the header (declares ";
    m += std::to_string(h.elements[static_cast<size_t>(h.vertex)].count) + " vertices and ";
    m += std::to_string(faces) + " faces; read " + std::to_string(points.size()) + " and ";
    m += std::to_string(polygons.size());
    m += "): truncated or malformed";
    if (!detail.empty()) {
      m += " (";
      m += e.name + " " + std::to_string(item) + ": ";
      m += detail;
      m += ")";
    }
    diags.error(name, 0, std::move(m));
    return {std::nullopt, std::move(diags)};
  };
  for (size_t ei = 0; ei < h.elements.size(); ++ei) {
    const PlyElement& e = h.elements[ei];
    if (e.properties.empty()) continue;  // its items hold nothing to read
    const bool vertex = static_cast<int>(ei) == h.vertex;
    const bool face = static_cast<int>(ei) == h.face;
    // Reserved for no more items than the bytes left can hold: a count that claims more is
    // found out by reading, not by allocating it.
    size_t item_bytes = 0;
    for (const PlyProperty& p : e.properties)
      item_bytes += body.ascii() ? 1 : size_of(p.count_type ? *p.count_type : p.type);
    const size_t expected =
        std::min<size_t>(static_cast<size_t>(e.count), body.bytes_left() / item_bytes);
    if (vertex) points.reserve(expected);
    if (face) polygons.reserve(expected);
    for (int64_t i = 0; i < e.count; ++i) {
      Vec3 position{0, 0, 0};
      Polygon polygon;
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const PlyProperty& p = e.properties[k];
        double value = 0;
        if (!p.count_type) {
          if (!body.read(p.type, value, malformed)) return fail(e, i, p, {});
          for (int c = 0; c < 3; ++c) {
            if (vertex && static_cast<int>(k) == h.xyz[c]) position[c] = value;
          }
          continue;
        }
        if (!body.read(*p.count_type, value, malformed)) return fail(e, i, p, {});
        if (value < 0) {
          malformed = "a list of negative length ";
          malformed += std::to_string(static_cast<int64_t>(value));
          return fail(e, i, p, {});
        }
        // A value takes at least one byte in ASCII and its size in binary.
        const auto length = static_cast<uint64_t>(value);
        if (length * (body.ascii() ? 1 : size_of(p.type)) > body.bytes_left()) {
          return fail(e, i, p,
                      cat("list ", p.name, " of length ", std::to_string(length),
                          ", more than the rest of the file holds"));
        }
        const bool keep = face && static_cast<int>(k) == h.indices;
        if (keep) polygon.reserve(static_cast<size_t>(length));
        for (uint64_t j = 0; j < length; ++j) {
          if (!body.read(p.type, value, malformed)) return fail(e, i, p, {});
          if (keep) polygon.push_back(static_cast<int64_t>(value));
        }
      }
      if (vertex) points.push_back(position);
      if (face) polygons.push_back(std::move(polygon));
    }
  }
  return to_soup(std::move(points), polygons, name, std::move(diags));
}

Result<MeshSoup> parse_ply_bytes(std::string_view bytes, const std::string& name) {
  Diagnostics diags;
  PlyHeader header;
  if (!parse_ply_header(bytes, name, header, diags)) return {std::nullopt, std::move(diags)};
  return parse_ply_body(bytes, header, name, std::move(diags));
}

}  // namespace

Result<MeshSoup> read_ply(const fs::path& path) {
  Result<detail::MappedFile> file = detail::MappedFile::open(path);
  if (!file) return {std::nullopt, std::move(file.diagnostics)};
  return parse_ply_bytes(file->bytes(), path.string());
}

Result<MeshSoup> parse_ply(std::string_view bytes, const std::string& display_name) {
  return parse_ply_bytes(bytes, display_name);
}

Result<MeshSoup> read_off(const fs::path& path) {
  using Point = CGAL::Exact_predicates_inexact_constructions_kernel::Point_3;
  const std::string name = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) return make_error<MeshSoup>(name, 0, "cannot open for reading");
  std::string first;
  in >> first;
  if (first.empty() || first.find("OFF") == std::string::npos) {
    return make_error<MeshSoup>(name, 1,
                                "not an OFF file: the first word must be OFF (or COFF, NOFF, ...)");
  }
  in.clear();
  in.seekg(0);
  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> polygons;
  if (!CGAL::IO::read_OFF(in, points, polygons, CGAL::parameters::verbose(false))) {
    return make_error<MeshSoup>(name, 0,
                                "malformed or truncated OFF body (counts line, vertices or faces)");
  }
  std::vector<Vec3> positions;
  positions.reserve(points.size());
  for (const Point& p : points)
    positions.push_back({p.x(), p.y(), p.z()});
  std::vector<Polygon> faces;
  faces.reserve(polygons.size());
  for (const auto& poly : polygons)
    faces.emplace_back(poly.begin(), poly.end());
  return to_soup(std::move(positions), faces, name, {});
}

}  // namespace semanticmesh::io
