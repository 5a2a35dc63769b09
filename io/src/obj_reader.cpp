// OBJ parsing. Hand-written because it is the hot path of district jobs (10^2-10^3 GB of
// OBJ a night): one pass over the bytes, numbers by fast_float, no allocation per line.
// bench/obj_parse_bench.cpp measures it against tinyobjloader, assimp and plain reading;
// the README records the ratio that justifies keeping it.

#include <cmath>
#include <fstream>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "file_bytes.hpp"
#include "obj_lexing.hpp"
#include "polygon_triangulation.hpp"
#include "semanticmesh/core/text.hpp"
#include "semanticmesh/io/mtl.hpp"
#include "semanticmesh/io/obj.hpp"

namespace semanticmesh::io {
namespace {

namespace fs = std::filesystem;

using detail::is_obj_space;
using detail::skip_obj_space;

struct Corner {
  int64_t v, vt, vn;  // as written (1-based, negative = relative); 0 = absent
};

class ObjParser {
 public:
  ObjParser(std::string_view text, const std::string& name, const fs::path& base_dir,
            const ObjReadOptions& options)
      : text_(text), name_(name), base_dir_(base_dir), options_(options) {}

  Result<MeshSoup> run() {
    reserve_for(text_.size());
    detail::for_each_obj_line(text_, [this](const char* p, const char* eol, bool unterminated) {
      ++line_;
      last_line_unterminated_ = unterminated;
      if (!unterminated) return parse_line(p, eol);
      const size_t v = soup_.positions.size(), vt = soup_.texcoords.size(),
                   vn = soup_.normals.size();
      parse_line(p, eol);
      if (!cut_line_bad_) return;
      // Nothing of a line the cut spoiled stays (a vertex at 0,0,0 would move the bounds).
      soup_.positions.resize(v);
      soup_.texcoords.resize(vt);
      soup_.normals.resize(vn);
    });
    if (last_line_unterminated_ && (options_.read_cut_short || error_count_ == 0)) warn_cut_short();
    finish();
    return make_result(std::move(soup_), std::move(diags_));
  }

 private:
  void reserve_for(size_t bytes) {
    // Typical textured photogrammetry OBJ: ~ 1 vertex per 90 bytes and 2 faces per vertex.
    const size_t v = bytes / 90;
    soup_.positions.reserve(v);
    soup_.texcoords.reserve(v);
    soup_.triangles.reserve(2 * v);
    soup_.triangle_texcoords.reserve(2 * v);
    soup_.triangle_normals.reserve(2 * v);
    soup_.face_material.reserve(2 * v);
    soup_.face_group.reserve(2 * v);
  }

  void error(std::string message) {
    if (last_line_unterminated_ && options_.read_cut_short) {  // see warn_cut_short
      cut_line_bad_ = true;
      return;
    }
    if (last_line_unterminated_)
      message += " (the file ends in the middle of this line: cut short?)";
    ++error_count_;
    if (error_count_ <= options_.max_errors) diags_.error(name_, line_, std::move(message));
  }

  // A file that does not end with a line end may have been cut short (an unfinished
  // transfer): what it holds is read, and the warning says so. Only a last line that does
  // not parse proves the cut (Lost::Geometry); one that parses is what every exporter that
  // omits the final newline writes, so nothing is said to be lost.
  void warn_cut_short() {
    diags_.warning(name_, line_,
                   cut_line_bad_
                       ? "the file ends in the middle of this line, which is incomplete: the "
                         "file was cut short (an unfinished copy?); the line is ignored and "
                         "whatever followed it is missing"
                       : "the file does not end with a line end: if it was cut short after "
                         "this line, whatever followed is missing (if the file is whole, end "
                         "it with a newline)",
                   cut_line_bad_ ? Lost::Geometry : Lost::Nothing);
  }

  void warn_once(std::string_view keyword, std::string message) {
    if (warned_.emplace(keyword).second) diags_.warning(name_, line_, std::move(message));
  }

  void parse_line(const char* p, const char* end) {
    p = skip_obj_space(p, end);
    if (p == end) return;
    if (*p == '#') return parse_comment(p + 1, end);
    const char* kw = p;
    while (p < end && !is_obj_space(*p))
      ++p;
    const std::string_view keyword(kw, static_cast<size_t>(p - kw));
    p = skip_obj_space(p, end);
    if (keyword == "v") return parse_vertex(p, end);
    if (keyword == "f") return parse_face(p, end);
    if (keyword == "vt") return parse_texcoord(p, end);
    if (keyword == "vn") return parse_normal(p, end);
    const std::string_view rest = trim(std::string_view(p, static_cast<size_t>(end - p)));
    if (keyword == "g" || keyword == "o") return set_group(rest);
    if (keyword == "usemtl") return set_material(rest);
    if (keyword == "mtllib") return load_library(rest);
    if (keyword == "s") {
      if (rest != "off" && rest != "0")
        warn_once(keyword, "smoothing groups ('s') are not kept; normals are kept where given");
      return;
    }
    warn_once(keyword, "unsupported statement '" + std::string(keyword.substr(0, 32)) +
                           "' skipped (reported once; later ones are skipped silently)");
  }

  void parse_comment(const char* p, const char* end) {
    const std::string_view c = trim(std::string_view(p, static_cast<size_t>(end - p)));
    auto value_of = [&](std::string_view key) -> std::optional<std::string_view> {
      if (c.size() > key.size() && c.substr(0, key.size()) == key)
        return trim(c.substr(key.size()));
      return std::nullopt;
    };
    if (auto srs = value_of("SRS:")) {
      Result<Crs> crs = parse_crs(*srs);
      if (!crs) {
        for (const auto& d : crs.diagnostics)
          diags_.warning(name_, line_, d.message + "; frame ignored");
        return;
      }
      frame_crs_ = *crs;
      frame_crs_line_ = line_;
    } else if (auto origin = value_of("SRSOrigin:")) {
      Result<Vec3> o = parse_origin(*origin);
      if (!o) {
        for (const auto& d : o.diagnostics)
          diags_.warning(name_, line_, d.message + "; frame ignored");
        return;
      }
      frame_origin_ = *o;
      frame_origin_line_ = line_;
    }
  }

  void parse_vertex(const char* p, const char* end) {
    const detail::ObjVertex v = detail::read_obj_vertex(p, end);
    if (v.status != detail::ObjVertex::Status::Ok)
      error(detail::obj_vertex_problem(v, soup_.positions.size() + 1));
    if (v.extra) warn_once("v+", "extra vertex values (w or colour) ignored");
    soup_.positions.push_back(v.xyz);  // a bad vertex too (0,0,0): later indices stay aligned
  }

  void parse_texcoord(const char* p, const char* end) {
    double c[3] = {0, 0, 0};
    const int n = detail::read_obj_numbers(p, end, c, 3);
    if (n < 1) {
      error("malformed texture coordinate ('vt u v')");
    } else if (!std::isfinite(c[0]) || !std::isfinite(c[1])) {
      error("texture coordinate " + std::to_string(soup_.texcoords.size() + 1) +
            " is not finite (NaN or infinity)");
    }
    soup_.texcoords.push_back({c[0], c[1]});
  }

  void parse_normal(const char* p, const char* end) {
    double c[3] = {0, 0, 0};
    const int n = detail::read_obj_numbers(p, end, c, 3);
    if (n != 3) {
      error("malformed normal ('vn x y z')");
    } else if (!std::isfinite(c[0]) || !std::isfinite(c[1]) || !std::isfinite(c[2])) {
      error("normal " + std::to_string(soup_.normals.size() + 1) + " is not finite");
    }
    soup_.normals.push_back({c[0], c[1], c[2]});
  }

  static bool read_index(const char*& p, const char* end, int64_t& value) {
    bool negative = false;
    if (p < end && (*p == '-' || *p == '+')) negative = *p++ == '-';
    if (p == end || *p < '0' || *p > '9') return false;
    int64_t v = 0;
    while (p < end && *p >= '0' && *p <= '9') {
      v = v * 10 + (*p++ - '0');
      if (v > (int64_t{1} << 40)) return false;
    }
    value = negative ? -v : v;
    return true;
  }

  // Resolves an OBJ index (1-based, or negative = relative to the current count).
  bool resolve(int64_t written, size_t count, const char* what, int32_t& out) {
    if (written == 0) {
      error(std::string(what) +
            " index 0 is invalid (OBJ indices start at 1; negative ones count back)");
      return false;
    }
    const int64_t idx = written > 0 ? written - 1 : static_cast<int64_t>(count) + written;
    if (idx < 0 || idx >= static_cast<int64_t>(count)) {
      error(std::string(what) + " index " + std::to_string(written) + " is out of range (" +
            std::to_string(count) + " defined before this line)");
      return false;
    }
    out = static_cast<int32_t>(idx);
    return true;
  }

  void parse_face(const char* p, const char* end) {
    corners_.clear();
    while ((p = skip_obj_space(p, end)) < end) {
      Corner c{0, 0, 0};
      if (!read_index(p, end, c.v))
        return error("malformed face corner (expected v, v/vt, v//vn or v/vt/vn)");
      if (p < end && *p == '/') {
        ++p;
        if (p < end && *p != '/' && !read_index(p, end, c.vt))
          return error("malformed texture index in face corner");
        if (p < end && *p == '/') {
          ++p;
          if (!read_index(p, end, c.vn)) return error("malformed normal index in face corner");
        }
      }
      if (p < end && !is_obj_space(*p))
        return error("malformed face corner (unexpected character)");
      corners_.push_back(c);
    }
    if (corners_.size() < 3) {
      return error("face has " + std::to_string(corners_.size()) + " corners, expected at least 3");
    }
    resolved_.resize(corners_.size());
    for (size_t i = 0; i < corners_.size(); ++i) {
      Resolved& r = resolved_[i];
      r = {kNone, kNone, kNone};
      if (!resolve(corners_[i].v, soup_.positions.size(), "vertex", r.v)) return;
      if (corners_[i].vt != 0 &&
          !resolve(corners_[i].vt, soup_.texcoords.size(), "texture coordinate", r.vt))
        return;
      if (corners_[i].vn != 0 && !resolve(corners_[i].vn, soup_.normals.size(), "normal", r.vn))
        return;
    }
    const int32_t group = current_group();
    if (resolved_.size() == 3) {
      emit(0, 1, 2, group);
      return;
    }
    polygon_.resize(resolved_.size());
    for (size_t i = 0; i < resolved_.size(); ++i)
      polygon_[i] = soup_.positions[resolved_[i].v];
    detail::triangulate_polygon(polygon_, ears_);
    for (const auto& t : ears_)
      emit(t[0], t[1], t[2], group);
  }

  void emit(int a, int b, int c, int32_t group) {
    const Resolved& x = resolved_[a];
    const Resolved& y = resolved_[b];
    const Resolved& z = resolved_[c];
    soup_.triangles.push_back({x.v, y.v, z.v});
    soup_.triangle_texcoords.push_back({x.vt, y.vt, z.vt});
    soup_.triangle_normals.push_back({x.vn, y.vn, z.vn});
    soup_.face_material.push_back(material_);
    soup_.face_group.push_back(group);
  }

  // Groups enter the table when their first face does, so empty "g" lines leave no trace
  // and a write -> read round trip gives the same table.
  int32_t current_group() {
    if (pending_group_.empty()) return kNone;
    if (group_ == kNone) group_ = soup_.group_index(pending_group_);
    return group_;
  }

  void set_group(std::string_view name) {
    pending_group_ = std::string(name);
    group_ = kNone;
  }

  void set_material(std::string_view name) {
    if (name.empty()) {
      material_ = kNone;
      return;
    }
    const std::string key(name);
    auto it = material_index_.find(key);
    if (it == material_index_.end()) {
      if (options_.load_materials) {
        diags_.warning(name_, line_,
                       "material '" + key + "' is not defined in any material library" +
                           (soup_.material_libraries.empty() ? " (the file names no mtllib)" : ""),
                       Lost::Appearance);
      }
      Material m;
      m.name = key;
      soup_.materials.push_back(m);
      it = material_index_.emplace(key, static_cast<int32_t>(soup_.materials.size() - 1)).first;
    }
    material_ = it->second;
  }

  void load_library(std::string_view names) {
    if (names.empty()) return warn_once("mtllib", "mtllib without a file name");
    // One file whose name has spaces, or several files separated by spaces. exists() with
    // an error code: a name the file system refuses (too long) must not throw.
    std::error_code ec;
    std::vector<std::string_view> files{names};
    if (!fs::exists(base_dir_ / fs::path(std::string(names)), ec)) files = split(names, " \t");
    for (std::string_view f : files) {
      soup_.material_libraries.emplace_back(f);
      if (!options_.load_materials) continue;
      const fs::path path = base_dir_ / fs::path(std::string(f));
      if (!fs::exists(path, ec)) {
        std::string m = "material library '";
        m += f;
        m += "' not found (looked in ";
        m += base_dir_.string();
        if (ec) {
          m += ": ";
          m += ec.message();
        }
        m += "); its materials will have no texture";
        diags_.warning(name_, line_, std::move(m), Lost::Appearance);
        continue;
      }
      const size_t before = soup_.materials.size();
      read_mtl(path, soup_.materials, diags_);
      for (size_t i = before; i < soup_.materials.size(); ++i) {
        material_index_.try_emplace(soup_.materials[i].name, static_cast<int32_t>(i));
      }
    }
  }

  void finish() {
    if (error_count_ > options_.max_errors) {
      diags_.error(name_, 0,
                   std::to_string(error_count_ - options_.max_errors) + " more errors not listed");
    }
    if (frame_crs_ && frame_origin_) {
      soup_.frame = LocalFrame{*frame_crs_, *frame_origin_};
    } else if (frame_crs_ || frame_origin_) {
      diags_.warning(name_, frame_crs_ ? frame_crs_line_ : frame_origin_line_,
                     std::string("frame comment incomplete: '# ") +
                         (frame_crs_ ? "SRSOrigin" : "SRS") +
                         ":' is missing; the file is read without a frame");
    }
  }

  struct Resolved {
    int32_t v, vt, vn;
  };

  std::string_view text_;
  const std::string& name_;
  fs::path base_dir_;
  const ObjReadOptions& options_;

  MeshSoup soup_;
  Diagnostics diags_;
  int64_t line_ = 0;
  bool last_line_unterminated_ = false;
  bool cut_line_bad_ = false;  // the unterminated last line did not parse
  size_t error_count_ = 0;
  std::unordered_set<std::string> warned_;

  std::string pending_group_;
  int32_t group_ = kNone;
  int32_t material_ = kNone;
  std::unordered_map<std::string, int32_t> material_index_;
  std::optional<Crs> frame_crs_;
  std::optional<Vec3> frame_origin_;
  int64_t frame_crs_line_ = 0, frame_origin_line_ = 0;

  // Reused per face: no allocation per line once warmed up.
  std::vector<Corner> corners_;
  std::vector<Resolved> resolved_;
  std::vector<Vec3> polygon_;
  std::vector<std::array<int, 3>> ears_;
};

}  // namespace

Result<MeshSoup> parse_obj(std::string_view text, const std::string& display_name,
                           const fs::path& base_dir, const ObjReadOptions& options) {
  return ObjParser(text, display_name, base_dir, options).run();
}

Result<MeshSoup> read_obj(const fs::path& path, const ObjReadOptions& options) {
  Result<detail::MappedFile> file = detail::MappedFile::open(path);
  if (!file) return {std::nullopt, std::move(file.diagnostics)};
  if (file->bytes().empty())
    return make_error<MeshSoup>(path.string(), 0, "the file is empty (0 bytes)");
  return parse_obj(file->bytes(), path.string(), path.parent_path(), options);
}

}  // namespace semanticmesh::io
