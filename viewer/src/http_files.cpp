#include "semanticmesh/viewer/http_files.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

#include "embedded_files.hpp"

namespace semanticmesh::viewer {
namespace {

namespace fs = std::filesystem;

// A relative path made of plain names only: no "..", no "." or empty segment, no
// backslash or NUL (a request must not reach outside the folder it names).
bool safe_relative(std::string_view rel) {
  if (rel.empty() || rel.find('\\') != std::string_view::npos ||
      rel.find('\0') != std::string_view::npos)
    return false;
  size_t start = 0;
  while (start <= rel.size()) {
    const size_t end = std::min(rel.find('/', start), rel.size());
    const std::string_view segment = rel.substr(start, end - start);
    if (segment.empty() || segment == "." || segment == "..") return false;
    start = end + 1;
  }
  return true;
}

ServedFile from_folder(const fs::path& root, std::string_view rel) {
  ServedFile f;
  if (!safe_relative(rel)) {
    f.status = 400;
    f.content_type = "text/plain";
    f.body = "bad path\n";
    return f;
  }
  const fs::path file = root / fs::path(std::string(rel));
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    f.content_type = "text/plain";
    f.body = "not found\n";
    return f;
  }
  std::ifstream in(file, std::ios::binary);
  f.body.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (in.bad()) {
    f.status = 404;
    f.content_type = "text/plain";
    f.body = "cannot read\n";
    return f;
  }
  f.status = 200;
  f.content_type = content_type_of(file);
  return f;
}

ServedFile viewer_file(const ViewerSite& site, std::string_view name) {
  if (!safe_relative(name)) return {400, "text/plain", "bad path\n"};
  if (site.viewer_dir) return from_folder(*site.viewer_dir, name);
  for (const EmbeddedFile& e : embedded_files()) {
    if (e.name == name) return {200, content_type_of(std::string(name)), std::string(e.data)};
  }
  return {404, "text/plain", "not found\n"};
}

}  // namespace

std::string content_type_of(const fs::path& file) {
  static const std::map<std::string, std::string> types{
      {".html", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},
      {".glb", "model/gltf-binary"},
      {".gltf", "model/gltf+json"},
      {".bin", "application/octet-stream"},
      {".png", "image/png"},
      {".jpg", "image/jpeg"},
      {".jpeg", "image/jpeg"},
      {".webp", "image/webp"},
      {".ktx2", "image/ktx2"},
      {".svg", "image/svg+xml"},
      {".wasm", "application/wasm"},
      {".xml", "application/xml"},
      {".csv", "text/csv; charset=utf-8"},
      {".txt", "text/plain; charset=utf-8"},
      {".obj", "text/plain; charset=utf-8"},
      {".mtl", "text/plain; charset=utf-8"},
  };
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const auto it = types.find(ext);
  return it == types.end() ? "application/octet-stream" : it->second;
}

ServedFile serve(const ViewerSite& site, std::string_view path) {
  if (path == "/" || path == "/index.html") return viewer_file(site, "index.html");
  if (path.starts_with("/viewer/")) return viewer_file(site, path.substr(8));
  if (path.starts_with("/cesium/")) return from_folder(site.cesium, path.substr(8));
  if (path.starts_with("/")) return from_folder(site.out, path.substr(1));
  return {400, "text/plain", "bad path\n"};
}

}  // namespace semanticmesh::viewer
