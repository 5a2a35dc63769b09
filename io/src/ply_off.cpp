// PLY and OFF through CGAL's readers. CGAL says only "false" when a file is bad, so the
// header is checked here first (with line numbers), and the body's indices and numbers
// after: CGAL does not check that face indices are in range.

#include "semanticmesh/io/ply_off.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/OFF.h>
#include <CGAL/IO/PLY.h>

#include <cmath>
#include <fstream>
#include <set>

#include "polygon_triangulation.hpp"
#include "semanticmesh/core/text.hpp"

namespace semanticmesh::io {

namespace fs = std::filesystem;

namespace {

using Point = CGAL::Exact_predicates_inexact_constructions_kernel::Point_3;
using Polygon = std::vector<std::size_t>;

struct HeaderCounts {
  int64_t vertices = -1;
  int64_t faces = -1;
};

// Checks a PLY header; returns the declared counts or diagnostics with line numbers.
HeaderCounts check_ply_header(std::istream& in, const std::string& name, Diagnostics& diags) {
  HeaderCounts counts;
  std::string line;
  int64_t line_no = 0;
  bool format_seen = false, ended = false;
  std::string element;
  int64_t vertex_line = 0;    // the vertex element's line
  std::set<std::string> xyz;  // which of its x, y, z properties the header declares
  while (line_no < 10000 && std::getline(in, line)) {
    ++line_no;
    const std::string_view l = trim(line);
    const auto tok = split(l, " \t");
    if (line_no == 1) {
      if (l != "ply") {
        diags.error(name, 1, "not a PLY file: the first line must be 'ply'");
        return counts;
      }
      continue;
    }
    if (tok.empty() || tok[0] == "comment" || tok[0] == "obj_info") continue;
    if (tok[0] == "end_header") {
      ended = true;
      break;
    }
    if (tok[0] == "format") {
      format_seen = true;
      if (tok.size() != 3 || (tok[1] != "ascii" && tok[1] != "binary_little_endian" &&
                              tok[1] != "binary_big_endian")) {
        diags.error(name, line_no,
                    "unknown PLY format line '" + std::string(l.substr(0, 60)) +
                        "' (expected 'format ascii|binary_little_endian|binary_big_endian 1.0')");
      }
    } else if (tok[0] == "element") {
      int64_t n = -1;
      double d = -1;
      if (tok.size() != 3 || !parse_double(tok[2], d) || d < 0 || d != std::floor(d)) {
        diags.error(name, line_no, "malformed element line (expected 'element <name> <count>')");
        continue;
      }
      n = static_cast<int64_t>(d);
      element = std::string(tok[1]);
      if (element == "vertex" || element == "vertices") {
        counts.vertices = n;
        vertex_line = line_no;
      }
      if (element == "face" || element == "faces") counts.faces = n;
    } else if (tok[0] == "property") {
      if ((element == "vertex" || element == "vertices") && tok.size() >= 3) {
        const std::string_view p = tok.back();
        if (p == "x" || p == "y" || p == "z") xyz.insert(std::string(p));
        if (p == "s" || p == "t" || p == "u" || p == "v" || p == "texture_u" || p == "texture_v" ||
            p == "red" || p == "nx")
          diags.warning(
              name, line_no,
              "vertex property '" + std::string(p) + "' is not read (positions and faces only)");
      } else if ((element == "face" || element == "faces") && tok.back() == "texcoord") {
        diags.warning(name, line_no, "face texture coordinates are not read from PLY");
      }
    } else {
      diags.error(name, line_no,
                  "unknown PLY header statement '" + std::string(tok[0].substr(0, 32)) + "'");
    }
  }
  if (!diags.has_errors()) {
    if (!format_seen) diags.error(name, 2, "PLY header has no 'format' line");
    if (!ended)
      diags.error(name, line_no, "PLY header never ends (no 'end_header' line): truncated?");
    if (counts.vertices < 0) diags.error(name, line_no, "PLY header declares no vertex element");
    // A position without z would be read from the wrong numbers (or as 0): not a guess we make.
    if (counts.vertices >= 0 && xyz.size() != 3) {
      std::string missing;
      for (const char* c : {"x", "y", "z"}) {
        if (!xyz.count(c)) missing += missing.empty() ? c : std::string(", ") + c;
      }
      diags.error(name, vertex_line,
                  "the vertex element has no property " + missing +
                      " (a position needs x, y and z): fix the header or re-export the mesh");
    }
  }
  return counts;
}

// Finiteness and index checks, then triangulation, into a soup.
Result<MeshSoup> to_soup(const std::vector<Point>& points, const std::vector<Polygon>& polygons,
                         const std::string& name, Diagnostics diags) {
  MeshSoup soup;
  soup.positions.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const Point& p = points[i];
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z())) {
      diags.error(name, 0,
                  "vertex " + std::to_string(i) + " has a non-finite coordinate (NaN or infinity)");
      if (diags.error_count() > 20) break;
    }
    soup.positions.push_back({p.x(), p.y(), p.z()});
  }
  std::vector<Vec3> corners;
  std::vector<std::array<int, 3>> ears;
  for (size_t f = 0; f < polygons.size() && diags.error_count() <= 20; ++f) {
    const Polygon& poly = polygons[f];
    bool ok = poly.size() >= 3;
    if (!ok)
      diags.error(name, 0,
                  "face " + std::to_string(f) + " has " + std::to_string(poly.size()) +
                      " corners, expected at least 3");
    for (size_t v : poly) {
      if (ok && v >= points.size()) {
        diags.error(name, 0,
                    "face " + std::to_string(f) + " uses vertex " + std::to_string(v) +
                        ", but there are only " + std::to_string(points.size()));
        ok = false;
      }
    }
    if (!ok) continue;
    corners.clear();
    for (size_t v : poly)
      corners.push_back(soup.positions[v]);
    detail::triangulate_polygon(corners, ears);
    for (const auto& t : ears) {
      soup.add_triangle({static_cast<int32_t>(poly[t[0]]), static_cast<int32_t>(poly[t[1]]),
                         static_cast<int32_t>(poly[t[2]])});
    }
  }
  return make_result(std::move(soup), std::move(diags));
}

}  // namespace

Result<MeshSoup> read_ply(const fs::path& path) {
  const std::string name = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) return make_error<MeshSoup>(name, 0, "cannot open for reading");
  Diagnostics diags;
  const HeaderCounts counts = check_ply_header(in, name, diags);
  if (diags.has_errors()) return {std::nullopt, std::move(diags)};
  in.clear();
  in.seekg(0);
  std::vector<Point> points;
  std::vector<Polygon> polygons;
  if (!CGAL::IO::read_PLY(in, points, polygons, CGAL::parameters::verbose(false)) ||
      static_cast<int64_t>(points.size()) != counts.vertices ||
      (counts.faces >= 0 && static_cast<int64_t>(polygons.size()) != counts.faces)) {
    diags.error(name, 0,
                "the body does not match the header (declares " + std::to_string(counts.vertices) +
                    " vertices and " + std::to_string(std::max<int64_t>(counts.faces, 0)) +
                    " faces; read " + std::to_string(points.size()) + " and " +
                    std::to_string(polygons.size()) + "): truncated or malformed");
    return {std::nullopt, std::move(diags)};
  }
  return to_soup(points, polygons, name, std::move(diags));
}

Result<MeshSoup> read_off(const fs::path& path) {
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
  std::vector<Polygon> polygons;
  if (!CGAL::IO::read_OFF(in, points, polygons, CGAL::parameters::verbose(false))) {
    return make_error<MeshSoup>(name, 0,
                                "malformed or truncated OFF body (counts line, vertices or faces)");
  }
  return to_soup(points, polygons, name, {});
}

}  // namespace semanticmesh::io
