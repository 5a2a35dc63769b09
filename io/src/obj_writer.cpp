#include <charconv>
#include <string>

#include "file_bytes.hpp"
#include "semanticmesh/core/text.hpp"
#include "semanticmesh/io/mtl.hpp"
#include "semanticmesh/io/obj.hpp"

namespace semanticmesh::io {

namespace fs = std::filesystem;

namespace {

void append_int(std::string& out, int64_t v) {
  char buf[24];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, ptr);
}

void append_vec(std::string& out, const char* keyword, const double* v, int n) {
  out += keyword;
  for (int k = 0; k < n; ++k) {
    out += ' ';
    append_double(out, v[k]);
  }
  out += '\n';
}

std::string format_obj(const MeshSoup& soup, const std::string& mtl_name,
                       const ObjWriteOptions& options) {
  std::string out;
  out.reserve(soup.positions.size() * 40 + soup.texcoords.size() * 30 + soup.triangles.size() * 40);
  out += "# written by SemanticMesh\n";
  if (!options.comment.empty()) out += "# " + options.comment + "\n";
  if (soup.frame) {
    // The local frame: coordinates below are relative to SRSOrigin in SRS.
    out += "# SRS: " + to_string(soup.frame->crs) + "\n";
    out += "# SRSOrigin: " + to_string(soup.frame->origin) + "\n";
  }
  if (!mtl_name.empty()) out += "mtllib " + mtl_name + "\n";
  for (const Vec3& p : soup.positions)
    append_vec(out, "v", p.data(), 3);
  for (const Vec2& t : soup.texcoords)
    append_vec(out, "vt", t.data(), 2);
  for (const Vec3& n : soup.normals)
    append_vec(out, "vn", n.data(), 3);

  int32_t group = kNone, material = kNone;
  for (size_t f = 0; f < soup.triangles.size(); ++f) {
    if (soup.face_group[f] != group) {
      group = soup.face_group[f];
      out += group == kNone ? std::string("g\n") : "g " + soup.groups[group].name + "\n";
    }
    if (soup.face_material[f] != material) {
      material = soup.face_material[f];
      out += material == kNone ? std::string("usemtl\n")
                               : "usemtl " + soup.materials[material].name + "\n";
    }
    out += 'f';
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      append_int(out, soup.triangles[f][k] + 1);
      const int32_t t = soup.triangle_texcoords[f][k];
      const int32_t n = soup.triangle_normals[f][k];
      if (t != kNone || n != kNone) out += '/';
      if (t != kNone) append_int(out, t + 1);
      if (n != kNone) {
        out += '/';
        append_int(out, n + 1);
      }
    }
    out += '\n';
  }
  return out;
}

}  // namespace

Diagnostics write_obj(const MeshSoup& soup, const fs::path& path, const ObjWriteOptions& options) {
  Diagnostics diags;
  if (const std::string bad = check_invariants(soup); !bad.empty()) {
    diags.error(path.string(), 0, "refusing to write inconsistent mesh data: " + bad);
    return diags;
  }
  const bool with_mtl = options.write_mtl && !soup.materials.empty();
  const fs::path mtl_path = fs::path(path).replace_extension(".mtl");
  if (with_mtl) {
    diags.append(
        detail::write_file_atomically(mtl_path, format_mtl(soup.materials, path.parent_path())));
    if (diags.has_errors()) return diags;
  }
  diags.append(detail::write_file_atomically(
      path, format_obj(soup, with_mtl ? mtl_path.filename().string() : std::string(), options)));
  return diags;
}

}  // namespace semanticmesh::io
