// The OSGB API: the tree walk (osgb_walk.cpp) feeding a soup, a count or nothing, and the
// images of the chosen geometry turned into materials.

#include "semanticmesh/io/osgb.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <memory>
#include <osg/BoundingSphere>

#include "osgb_geometry.hpp"
#include "osgb_texture.hpp"
#include "osgb_walk.hpp"
#include "semanticmesh/core/soup_edit.hpp"
#include "semanticmesh/io/jpeg.hpp"

namespace semanticmesh::io {
namespace {

namespace fs = std::filesystem;
using detail::GeometrySkips;
using detail::OsgFile;

// Embedded images are encoded again at this quality: high enough that a second
// generation loses little (and 4:4:4 chroma, as stb uses above 90).
constexpr int kJpegQuality = 95;

// "Tile_+000_+000_0.jpg" of "C:\\work\\Tile_+000_+000_0.jpg" or of a POSIX path.
std::string base_name(const std::string& file) {
  const size_t slash = file.find_last_of("/\\");
  return slash == std::string::npos ? file : file.substr(slash + 1);
}

std::string stem_of(const std::string& file) {
  const std::string b = base_name(file);
  const size_t dot = b.rfind('.');
  return dot == std::string::npos || dot == 0 ? b : b.substr(0, dot);
}

struct SkipText {
  size_t GeometrySkips::*count;
  const char* what;
  Lost lost;
};
constexpr SkipText kSkipTexts[] = {
    {&GeometrySkips::out_of_range,
     " triangle(s) with a vertex index out of range were skipped (a corrupt index list)",
     Lost::Geometry},
    {&GeometrySkips::not_triangles,
     " primitive set(s) of points or lines were skipped: only surfaces are read", Lost::Nothing},
    {&GeometrySkips::no_vertices,
     " geometry(ies) without a 3D vertex array (Vec3Array or Vec3dArray) were skipped",
     Lost::Geometry},
    {&GeometrySkips::bad_texcoords,
     " geometry(ies) have unit-0 texture coordinates that are not 2D or not one per vertex: "
     "read without them",
     Lost::Appearance},
};

void report_skips(const GeometrySkips& s, const std::string& file, Diagnostics& diags) {
  for (const SkipText& t : kSkipTexts) {
    if (s.*t.count) diags.warning(file, 0, std::to_string(s.*t.count) + t.what, t.lost);
  }
}

// Builds the soup: geometry appended, one material per distinct image.
class SoupBuilder : public detail::GeometryVisitor {
 public:
  explicit SoupBuilder(fs::path tile_folder) : tile_folder_(std::move(tile_folder)) {}

  Diagnostics geometry(const osg::Geometry& g, const osg::Matrixd& m, const osg::Image* image,
                       const OsgFile& file, const fs::path& name) override {
    Diagnostics diags;
    const int32_t material = image ? material_of(*image, file, name, diags) : kNone;
    diags.append(detail::append_geometry(g, m, material, name.string(), soup, skips_));
    return diags;
  }

  Diagnostics end_file(const fs::path& name) override {
    Diagnostics diags;
    report_skips(skips_, name.string(), diags);
    skips_ = {};
    per_file_.clear();  // image pointers of a released file may be reused
    unnamed_ = 0;
    return diags;
  }

  MeshSoup soup;

 private:
  int32_t material_of(const osg::Image& image, const OsgFile& file, const fs::path& name,
                      Diagnostics& diags) {
    if (auto it = per_file_.find(&image); it != per_file_.end()) return it->second;
    const int32_t index = new_material(image, file, name, diags);
    per_file_[&image] = index;
    return index;
  }

  int32_t new_material(const osg::Image& image, const OsgFile& file, const fs::path& name,
                       Diagnostics& diags) {
    if (auto ext = file.external_images.find(&image); ext != file.external_images.end()) {
      const std::string key = ext->second.string();
      if (auto it = external_.find(key); it != external_.end()) return it->second;
      Material mat;
      mat.texture = ext->second.filename().string();
      mat.texture_path = ext->second;
      const std::string stem = stem_of(mat.texture);
      const int32_t index = add(std::move(mat), stem);
      external_[key] = index;
      return index;
    }
    std::string stem = stem_of(image.getFileName());
    if (stem.empty()) stem = name.stem().string() + "_tex" + std::to_string(unnamed_++);
    std::string problem;
    std::optional<ImageRgb> rgb = detail::image_rgb(image, problem);
    Result<std::string> jpeg;
    if (rgb) {
      jpeg = encode_jpeg(*rgb, name.string(), kJpegQuality);
      if (!jpeg) problem = jpeg.diagnostics.items().front().message;
    }
    if (!rgb || !jpeg) {
      diags.warning(name.string(), 0,
                    "texture '" + base_name(image.getFileName()) +
                        "' cannot be converted: " + problem + "; its faces are read untextured",
                    Lost::Appearance);
      return kNone;
    }
    // The same image embedded by several files (same name, same pixels) is one material.
    for (int32_t i : embedded_[stem]) {
      if (*soup.materials[i].texture_bytes == *jpeg) return i;
    }
    Material mat;
    mat.texture_bytes = std::make_shared<const std::string>(std::move(*jpeg));
    const int32_t index = add(std::move(mat), stem);
    embedded_[stem].push_back(index);
    Material& added = soup.materials[index];
    added.texture = added.name + ".jpg";
    added.texture_path = tile_folder_ / added.texture;
    return index;
  }

  // Adds `mat` named `wanted`, or wanted_2, wanted_3... when the name is taken.
  int32_t add(Material mat, const std::string& wanted) {
    std::string n = wanted.empty() ? "texture" : wanted;
    for (int k = 2; !names_.insert(n).second; ++k)
      n = wanted + "_" + std::to_string(k);
    mat.name = n;
    soup.materials.push_back(std::move(mat));
    return static_cast<int32_t>(soup.materials.size() - 1);
  }

  fs::path tile_folder_;
  GeometrySkips skips_;
  std::map<const osg::Image*, int32_t> per_file_;
  std::map<std::string, int32_t> external_;
  std::map<std::string, std::vector<int32_t>> embedded_;
  std::set<std::string> names_;
  int unnamed_ = 0;
};

// Counts what SoupBuilder would keep, one geometry at a time.
class Counter : public detail::GeometryVisitor {
 public:
  Diagnostics geometry(const osg::Geometry& g, const osg::Matrixd& m, const osg::Image* image,
                       const OsgFile& file, const fs::path& name) override {
    MeshSoup scratch;
    Diagnostics diags = detail::append_geometry(g, m, kNone, name.string(), scratch, skips_);
    summary.faces += scratch.face_count();
    summary.vertices += scratch.vertex_count();
    const Bounds b = bounds(scratch);
    if (!b.empty) {
      for (int k = 0; k < 3; ++k) {
        summary.bounds.min[k] =
            summary.bounds.empty ? b.min[k] : std::min(summary.bounds.min[k], b.min[k]);
        summary.bounds.max[k] =
            summary.bounds.empty ? b.max[k] : std::max(summary.bounds.max[k], b.max[k]);
      }
      summary.bounds.empty = false;
    }
    if (image) {
      // By where it lies, else by its name: the images are not decoded here, and each
      // file embeds its own copy of a shared atlas.
      auto ext = file.external_images.find(image);
      const bool fresh =
          ext != file.external_images.end() ? names_.insert("file:" + ext->second.string()).second
          : image->getFileName().empty()    ? per_file_.insert(image).second
                                            : names_.insert("name:" + image->getFileName()).second;
      summary.textures += fresh;
    }
    return diags;
  }
  Diagnostics end_file(const fs::path& name) override {
    Diagnostics diags;
    report_skips(skips_, name.string(), diags);
    skips_ = {};
    per_file_.clear();
    return diags;
  }

  OsgbTreeSummary summary;

 private:
  GeometrySkips skips_;
  std::set<const osg::Image*> per_file_;
  std::set<std::string> names_;
};

}  // namespace

std::optional<int> osgb_level_of(const std::string& file_name) {
  for (size_t at = file_name.find("_L"); at != std::string::npos;
       at = file_name.find("_L", at + 1)) {
    const char* begin = file_name.data() + at + 2;
    const char* end = file_name.data() + file_name.size();
    int n = -1;
    const auto [ptr, ec] = std::from_chars(begin, end, n);
    if (ec == std::errc() && ptr != begin && ptr != end && *ptr == '_' && n >= 0) return n;
  }
  return std::nullopt;
}

Result<OsgbTileSummary> scan_osgb_tile(const fs::path& root_osgb) {
  Result<OsgFile> file = detail::read_osg_file(root_osgb, true);
  if (!file) return {std::nullopt, std::move(file.diagnostics)};
  // The root's bound unions its children's, transforms applied; a PagedLOD with a user
  // centre reports that centre and radius, which ContextCapture makes cover its files.
  const osg::BoundingSphere sphere = file->node->getBound();
  OsgbTileSummary summary;
  if (sphere.valid()) {
    const osg::Vec3d c = sphere.center();
    // The sphere is float: a margin for its rounding (1e-7 relative) and the vertices'.
    const double r = sphere.radius() + 1e-3 +
                     1e-6 * std::max({std::abs(c.x()), std::abs(c.y()), std::abs(c.z()), 1.0});
    summary.bounds.min = {c.x() - r, c.y() - r, c.z() - r};
    summary.bounds.max = {c.x() + r, c.y() + r, c.z() + r};
    summary.bounds.empty = false;
  }
  return make_result(std::move(summary), std::move(file.diagnostics));
}

Result<MeshSoup> read_osgb_tile(const fs::path& root_osgb, const OsgbReadOptions& options) {
  SoupBuilder builder(root_osgb.parent_path());
  Result<detail::WalkSummary> walk =
      detail::walk_osgb_tree(root_osgb, {options.lod, false, options.trial_process}, builder);
  merge_identical_positions(builder.soup);  // OSG's vertex per position and texcoord
  return make_result(std::move(builder.soup), std::move(walk.diagnostics));
}

Result<OsgbTreeSummary> describe_osgb_tile(const fs::path& root_osgb,
                                           const OsgbReadOptions& options) {
  Counter counter;
  Result<detail::WalkSummary> walk =
      detail::walk_osgb_tree(root_osgb, {options.lod, true, options.trial_process}, counter);
  if (walk) {
    counter.summary.levels = std::move(walk->levels);
    counter.summary.files = std::move(walk->files);
  }
  return make_result(std::move(counter.summary), std::move(walk.diagnostics));
}

Result<MeshSoup> parse_osgb(std::string_view bytes, const std::string& display_name,
                            const fs::path& base_dir) {
  Result<OsgFile> file = detail::parse_osg_bytes(std::string(bytes), display_name, base_dir, true);
  if (!file) return {std::nullopt, std::move(file.diagnostics)};
  SoupBuilder builder(base_dir);
  Diagnostics diags = std::move(file.diagnostics);
  diags.append(detail::walk_osgb_file(*file, fs::path(display_name), builder));
  merge_identical_positions(builder.soup);
  return make_result(std::move(builder.soup), std::move(diags));
}

}  // namespace semanticmesh::io
