// ContextCapture's tree: a PagedLOD whose FileName i is empty has its level's geometry
// inline as child i; a non-empty FileName names the file that replaces it one level
// finer. Files are walked depth first in the order the scene names them, each one read,
// traversed and released before its children are read (memory stays one branch deep).

#include "osgb_walk.hpp"

#include <algorithm>
#include <osg/LOD>
#include <osg/PagedLOD>
#include <osg/Texture>
#include <osg/Transform>
#include <system_error>

#include "semanticmesh/io/osgb.hpp"

namespace semanticmesh::io::detail {
namespace {

namespace fs = std::filesystem;

constexpr int kMaxNodeDepth = 256;  // deeper nesting is a corrupt or hostile file
constexpr int kMaxFileDepth = 64;   // ContextCapture's trees are some 10-25 levels deep

struct ChildFile {
  fs::path path;
  bool active = false;  // whether its geometry can be chosen
};

struct FileState {
  FileState(const OsgFile& f, const fs::path& n) : file(f), name(n), folder(n.parent_path()) {}
  const OsgFile& file;
  const fs::path& name;
  fs::path folder;            // where its child file names are resolved by default
  bool active = false;        // its geometry outside refined PagedLODs is chosen
  bool inline_level = false;  // the inline children of its refined PagedLODs are chosen
  bool follow_files = true;
  bool refined = false;  // it has a PagedLOD naming a file
  bool too_deep = false;
  std::vector<ChildFile> children;
  Diagnostics diags;
};

const osg::Texture* unit0_texture(const osg::StateSet* ss, const osg::Texture* inherited) {
  if (!ss) return inherited;
  const auto* t =
      dynamic_cast<const osg::Texture*>(ss->getTextureAttribute(0, osg::StateAttribute::TEXTURE));
  return t ? t : inherited;
}

// The child a LOD shows closest up: the largest pixel size on screen, or the smallest
// distance from the eye.
const osg::Node* finest_child(const osg::LOD& lod) {
  const unsigned n = std::min<unsigned>(lod.getNumChildren(), lod.getNumRanges());
  if (n == 0) return lod.getNumChildren() > 0 ? lod.getChild(0) : nullptr;
  const bool pixels = lod.getRangeMode() == osg::LOD::PIXEL_SIZE_ON_SCREEN;
  unsigned best = 0;
  for (unsigned i = 1; i < n; ++i) {
    if (pixels ? lod.getMaxRange(i) > lod.getMaxRange(best)
               : lod.getMinRange(i) < lod.getMinRange(best))
      best = i;
  }
  return lod.getChild(best);
}

// A PagedLOD's file name resolved: against its database path (OSG sets it to the folder
// of the file it read), else the folder of the file naming it. Windows separators as
// ContextCapture may write them.
fs::path resolve_child(const osg::PagedLOD& plod, std::string name, const fs::path& folder) {
  std::replace(name.begin(), name.end(), '\\', '/');
  const fs::path file(name);
  if (file.is_absolute()) return file;
  std::string base = plod.getDatabasePath();
  std::replace(base.begin(), base.end(), '\\', '/');
  // A relative database path is taken as OSG takes it: from the current folder (ours, as
  // OSG sets it, is the file's folder as it was given).
  const fs::path dir = base.empty() ? folder : fs::path(base);
  return (dir / file).lexically_normal();
}

class SceneWalk {
 public:
  SceneWalk(GeometryVisitor& visitor, bool visit_all) : visitor_(visitor), visit_all_(visit_all) {}

  void node(const osg::Node& n, const osg::Matrixd& m, const osg::Texture* tex, bool active,
            FileState& f, int depth) {
    if (f.diags.has_errors()) return;
    if (depth > kMaxNodeDepth) {
      f.too_deep = true;
      return;
    }
    tex = unit0_texture(n.getStateSet(), tex);
    if (const osg::Geometry* g = n.asGeometry()) {
      if (active) {
        const osg::Image* image = tex ? tex->getImage(0) : nullptr;
        f.diags.append(visitor_.geometry(*g, m, image, f.file, f.name));
      }
      return;
    }
    osg::Matrixd local = m;
    if (const osg::Transform* t = n.asTransform()) t->computeLocalToWorldMatrix(local, nullptr);
    const osg::Group* group = n.asGroup();
    if (!group) return;
    if (const auto* plod = dynamic_cast<const osg::PagedLOD*>(group)) {
      if (paged(*plod, local, tex, active, f, depth)) return;
    }
    if (const auto* lod = dynamic_cast<const osg::LOD*>(group)) {
      if (const osg::Node* c = finest_child(*lod)) node(*c, local, tex, active, f, depth + 1);
      return;
    }
    for (unsigned i = 0; i < group->getNumChildren(); ++i) {
      if (const osg::Node* c = group->getChild(i)) node(*c, local, tex, active, f, depth + 1);
    }
  }

 private:
  // false when the PagedLOD names no file (then it is a plain LOD).
  bool paged(const osg::PagedLOD& plod, const osg::Matrixd& m, const osg::Texture* tex, bool active,
             FileState& f, int depth) {
    std::vector<fs::path> files;
    for (unsigned i = 0; i < plod.getNumFileNames(); ++i) {
      if (!plod.getFileName(i).empty())
        files.push_back(resolve_child(plod, plod.getFileName(i), f.folder));
    }
    if (files.empty()) return false;
    f.refined = true;
    const bool inline_active = active && (f.inline_level || !f.follow_files);
    if (inline_active) {
      for (unsigned i = 0; i < plod.getNumChildren(); ++i) {
        const bool file_child = i < plod.getNumFileNames() && !plod.getFileName(i).empty();
        if (!file_child && plod.getChild(i)) node(*plod.getChild(i), m, tex, true, f, depth + 1);
      }
    }
    const bool child_active = active && !f.inline_level;
    if (f.follow_files && (child_active || visit_all_)) {
      for (fs::path& p : files)
        f.children.push_back({std::move(p), child_active});
    }
    return true;
  }

  GeometryVisitor& visitor_;
  bool visit_all_;
};

std::string list_levels(const std::set<int>& levels) {
  std::string s;
  for (int n : levels)
    s += (s.empty() ? "" : ", ") + std::to_string(n);
  return s.empty() ? "none (no file is named _L<n>_)" : s;
}

class NoVisitor : public GeometryVisitor {
 public:
  Diagnostics geometry(const osg::Geometry&, const osg::Matrixd&, const osg::Image*, const OsgFile&,
                       const fs::path&) override {
    return {};
  }
  Diagnostics end_file(const fs::path&) override { return {}; }
};

class TreeWalk {
 public:
  TreeWalk(const WalkOptions& o, GeometryVisitor& v)
      : options_(o), visitor_(v), scene_(v, o.visit_all) {}

  void file(const fs::path& path, bool active, const fs::path* named_by, int depth) {
    if (diags.has_errors()) return;
    std::error_code ec;
    const fs::path key = fs::weakly_canonical(path, ec);
    if (!seen_.insert(ec ? path.lexically_normal().string() : key.string()).second) {
      diags.warning(path.string(), 0,
                    "named again by " + (named_by ? named_by->string() : std::string("?")) +
                        " (a loop or a shared child): read once");
      return;
    }
    if (depth > kMaxFileDepth) {
      diags.error(path.string(), 0,
                  "the tree of files is more than " + std::to_string(kMaxFileDepth) +
                      " levels deep: a loop of file names? (the tile is not read)");
      return;
    }
    Result<OsgFile> read = read_osg_file(path, options_.trial);
    if (!read) {
      if (named_by) {
        for (const Diagnostic& d : read.diagnostics) {
          Diagnostic e = d;
          if (e.severity == Severity::Error)
            e.message += " (a child file named by " + named_by->string() +
                         "; the tile is not read in part: restore the file from the delivery)";
          diags.add(std::move(e));
        }
      } else {
        diags.append(read.diagnostics);
      }
      return;
    }
    diags.append(read.diagnostics);
    summary.files.push_back(path);
    const std::optional<int> level = osgb_level_of(path.filename().string());
    if (level) summary.levels.insert(*level);
    if (active && level && level == options_.lod) lod_found_ = true;

    FileState f(*read, path);
    f.active = active;
    // At the requested level (or past it, where a branch skips it) the inline geometry
    // is chosen and finer files are not.
    f.inline_level = active && options_.lod && level && *level >= *options_.lod;
    scene_.node(*read->node, osg::Matrixd::identity(), nullptr, active, f, 0);
    if (!f.diags.has_errors()) f.diags.append(visitor_.end_file(path));
    if (f.too_deep) {
      f.diags.warning(path.string(), 0,
                      "nodes nested more than " + std::to_string(kMaxNodeDepth) +
                          " deep were skipped (a corrupt file?)",
                      Lost::Geometry);
    }
    if (active && options_.lod && !f.refined && (!level || *level < *options_.lod)) {
      f.diags.warning(path.string(), 0,
                      "this branch of the tree ends at " +
                          (level ? "level " + std::to_string(*level) : std::string("this file")) +
                          ", coarser than the requested level " + std::to_string(*options_.lod) +
                          ": its finest geometry stands in, so the tile stays covered");
    }
    diags.append(f.diags);
    std::vector<ChildFile> children = std::move(f.children);
    read = {};  // released before its children are read
    for (const ChildFile& c : children)
      file(c.path, c.active, &path, depth + 1);
  }

  bool level_missing() const { return !diags.has_errors() && options_.lod && !lod_found_; }

  Diagnostics diags;
  WalkSummary summary;
  bool lod_found_ = false;

 private:
  const WalkOptions& options_;
  GeometryVisitor& visitor_;
  SceneWalk scene_;
  std::set<std::string> seen_;
};

}  // namespace

Result<WalkSummary> walk_osgb_tree(const fs::path& root, const WalkOptions& options,
                                   GeometryVisitor& visitor) {
  if (options.lod && *options.lod < 0) {
    return make_error<WalkSummary>(
        root.string(), 0,
        "level of detail " + std::to_string(*options.lod) +
            " is invalid: levels are numbers >= 0 (the n of Tile_*_L<n>_*.osgb)");
  }
  TreeWalk walk(options, visitor);
  walk.file(root, true, nullptr, 0);
  if (walk.level_missing()) {
    // The files finer than where the walk stopped are read too, to list every level.
    std::set<int> levels = walk.summary.levels;
    if (!options.visit_all) {
      NoVisitor none;
      const WalkOptions every{options.lod, true, options.trial};  // outlives `all`, which keeps it
      TreeWalk all(every, none);
      all.file(root, true, nullptr, 0);
      levels.insert(all.summary.levels.begin(), all.summary.levels.end());
    }
    walk.diags.error(root.string(), 0,
                     "no file of this tile has level of detail " + std::to_string(*options.lod) +
                         " (_L" + std::to_string(*options.lod) +
                         "_ in its name); its levels: " + list_levels(levels));
  }
  return make_result(std::move(walk.summary), std::move(walk.diags));
}

Diagnostics walk_osgb_file(const OsgFile& file, const fs::path& name, GeometryVisitor& visitor) {
  SceneWalk scene(visitor, false);
  FileState f(file, name);
  f.active = true;
  f.follow_files = false;
  if (file.node) scene.node(*file.node, osg::Matrixd::identity(), nullptr, true, f, 0);
  if (!f.diags.has_errors()) f.diags.append(visitor.end_file(name));
  return std::move(f.diags);
}

}  // namespace semanticmesh::io::detail
