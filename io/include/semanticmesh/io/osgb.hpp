#pragma once
// OpenSceneGraph binary tiles (.osgb), as ContextCapture, Smart3D and DJI Terra deliver
// them: DIR/Data/Tile_<x>_<y>/Tile_<x>_<y>.osgb is the coarsest level, whose PagedLOD
// nodes name finer files Tile_<x>_<y>_L<n>_*.osgb in the same folder (n: the level,
// higher is finer), down to leaves without file children. A PagedLOD's inline children
// are its level's geometry; its file children replace them at the next level. Positions
// are in the tile set's frame (metadata.xml), as those of OBJ tiles.
//
// Read: Geometry vertices (float or double) under their accumulated transforms, texture
// coordinates of unit 0 (OpenGL's convention, which is OBJ's: v up), triangles of every
// primitive set (lists, strips, fans, quads, polygons), and the unit-0 Texture2D image
// of each geometry as one Material per distinct image. Not read: normals, colours,
// points and lines (skipped with a warning), other texture units.
// Textures: an image the file references by name and that exists beside it is given as
// that file (texture_path). An image the file embeds (OSG decodes it) is encoded again as
// JPEG, deterministically, into Material::texture_bytes with texture_path
// "<tile folder>/<name>.jpg", where nothing is written.
//
// OSG itself is silenced (its notify output is routed into the diagnostics, process
// wide, on first use) and stays out of this header.
// Thread safety: safe to call concurrently; the OSG reads themselves (one file at a
// time) are serialised by a mutex inside, the rest (conversion, JPEG encoding) runs in
// parallel. The trial reads (trial_process) run in worker processes: this program
// started again (posix_spawn of /proc/self/exe, one worker per reading thread, kept for
// the next file), which serves before reaching its main; see io/src/osg_trial.hpp.

#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/mesh_soup.hpp"

namespace semanticmesh::io {

struct OsgbReadOptions {
  // nullopt: the finest level of each branch of the tree. n: the geometry of the files
  // named `_L<n>_`; a branch that ends coarser contributes its finest level, with a
  // warning naming it, so that the tile stays covered.
  std::optional<int> lod;
  // Each file is first read by OSG in a worker process: OSG's osgb plugin crashes, loops
  // or exhausts memory on some corrupt files, which makes those an error naming the file
  // instead of the end of the process. Costs a second parse (bench_tile_read: 0.196 M
  // faces/s against 0.335 M without); false for trusted files.
  bool trial_process = true;
};

// Walks the PagedLOD tree from `root_osgb` (child file names resolved against the
// PagedLOD's database path, else the folder of the file naming them).
// Errors (no value): the root or any child file missing, empty or unreadable (named; a
// tile is never returned in part; a file OSG crashes on too, see trial_process), OSG's
// osgb plugin missing, a non-finite position, a requested level no file of the tree has
// (the error lists those it has), a negative level. Warnings: triangles with indices out of range
// (skipped, counted), points and lines (skipped), textures that cannot be read or converted
// (Lost::Appearance), a file named twice in the tree (read once).
Result<MeshSoup> read_osgb_tile(const std::filesystem::path& root_osgb,
                                const OsgbReadOptions& options = {});

struct OsgbTileSummary {
  // Holds the whole tile at every level: the box of the root's bounding sphere, which
  // a PagedLOD's centre and radius make cover its finer files (ContextCapture sets them
  // so). Empty when the root holds nothing.
  Bounds bounds;
};

// Cheap: reads the root file only (its geometry is not converted), to decide which tiles
// a building needs before any is read. Errors as read_osgb_tile's for the root file.
Result<OsgbTileSummary> scan_osgb_tile(const std::filesystem::path& root_osgb);

struct OsgbTreeSummary {
  std::set<int> levels;                      // the n of every `_L<n>_` file of the tree
  std::vector<std::filesystem::path> files;  // every file read, root first, depth first
  size_t faces = 0;                          // triangles at the chosen level
  size_t vertices = 0;                       // vertices of the geometries counted
  size_t textures = 0;  // distinct images at the chosen level (by file, else by name)
  Bounds bounds;        // of the chosen level's vertices
};

// The whole tree walked as read_osgb_tile walks it, geometry counted, not kept (files
// finer than the chosen level are read too, for `levels`). Errors as read_osgb_tile's.
Result<OsgbTreeSummary> describe_osgb_tile(const std::filesystem::path& root_osgb,
                                           const OsgbReadOptions& options = {});

// One file already in memory, its file children not followed: the geometry it holds
// itself, inline children of its PagedLODs included (the fuzz target's entry: the
// conversion read_osgb_tile applies to every file). External images are looked for in
// `base_dir`.
Result<MeshSoup> parse_osgb(std::string_view bytes, const std::string& display_name,
                            const std::filesystem::path& base_dir = {});

// The n of a file name "..._L<n>_...osgb" (the first such part), else nullopt.
std::optional<int> osgb_level_of(const std::string& file_name);

}  // namespace semanticmesh::io
