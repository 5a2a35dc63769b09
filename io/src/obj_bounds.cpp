// The bounds scan: the OBJ reader's line splitting and vertex parsing over `v` lines only,
// with no mesh built, so it runs near the speed of reading the bytes.

#include <algorithm>
#include <string>

#include "file_bytes.hpp"
#include "obj_lexing.hpp"
#include "semanticmesh/io/obj.hpp"

namespace semanticmesh::io {

Result<Bounds> scan_obj_bounds(const std::filesystem::path& obj) {
  Result<detail::MappedFile> file = detail::MappedFile::open(obj);
  if (!file) return {std::nullopt, std::move(file.diagnostics)};
  const std::string name = obj.string();
  if (file->bytes().empty()) return make_error<Bounds>(name, 0, "the file is empty (0 bytes)");

  Bounds b;
  size_t vertices = 0;
  int64_t line = 0;
  bool failed = false;
  Diagnostics diags;
  detail::for_each_obj_line(file->bytes(), [&](const char* p, const char* end, bool unterminated) {
    ++line;
    // The first bad vertex ends the scan: the full read lists them all.
    if (failed) return;
    p = detail::skip_obj_space(p, end);
    if (end - p < 1 || *p != 'v' || (end - p > 1 && !detail::is_obj_space(p[1]))) return;
    const detail::ObjVertex v = detail::read_obj_vertex(p + 1, end);
    ++vertices;
    if (v.status != detail::ObjVertex::Status::Ok) {
      if (unterminated) {  // cut short: read_obj ignores the line and warns
        --vertices;
        return;
      }
      diags.error(name, line, detail::obj_vertex_problem(v, vertices));
      failed = true;
      return;
    }
    for (int k = 0; k < 3; ++k) {
      b.min[k] = b.empty ? v.xyz[k] : std::min(b.min[k], v.xyz[k]);
      b.max[k] = b.empty ? v.xyz[k] : std::max(b.max[k], v.xyz[k]);
    }
    b.empty = false;
  });
  if (!failed && vertices == 0)
    diags.error(name, 0, "has no vertices ('v x y z' lines): not an OBJ mesh, or an empty one");
  return make_result(std::move(b), std::move(diags));
}

}  // namespace semanticmesh::io
