#pragma once
// The PagedLOD tree of an OSGB tile walked file by file, handing over the geometry of the
// chosen level (internal to io, for osgb.cpp).

#include <filesystem>
#include <optional>
#include <osg/Geometry>
#include <osg/Image>
#include <osg/Matrixd>
#include <set>
#include <string>
#include <vector>

#include "osg_file.hpp"
#include "semanticmesh/core/diagnostics.hpp"

namespace semanticmesh::io::detail {

class GeometryVisitor {
 public:
  virtual ~GeometryVisitor() = default;
  // A chosen geometry of `file` (named `name`) with its accumulated transform and the
  // image of its unit-0 texture (null when untextured). Errors end the walk.
  virtual Diagnostics geometry(const osg::Geometry& g, const osg::Matrixd& m,
                               const osg::Image* image, const OsgFile& file,
                               const std::filesystem::path& name) = 0;
  // The end of a file's geometry: per-file warnings go out here.
  virtual Diagnostics end_file(const std::filesystem::path& name) = 0;
};

struct WalkOptions {
  std::optional<int> lod;  // as OsgbReadOptions::lod
  bool visit_all = false;  // read the files finer than the chosen level too (their levels)
  bool trial = true;       // as OsgbReadOptions::trial_process
};

struct WalkSummary {
  std::set<int> levels;
  std::vector<std::filesystem::path> files;
};

// From the root file down. Errors (value absent): any file of the tree unreadable, a
// visitor's error, a requested level no file has.
Result<WalkSummary> walk_osgb_tree(const std::filesystem::path& root, const WalkOptions& options,
                                   GeometryVisitor& visitor);

// One file already read, its file children not followed: all its inline geometry.
Diagnostics walk_osgb_file(const OsgFile& file, const std::filesystem::path& name,
                           GeometryVisitor& visitor);

}  // namespace semanticmesh::io::detail
