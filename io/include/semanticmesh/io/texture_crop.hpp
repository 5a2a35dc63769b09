#pragma once
// A mesh's textures cut down to the parts its faces use. A building split out of a tile
// uses a small share of the tile's atlas; embedding the whole atlas in each of its GLBs
// (and again in every level of detail above them) is most of a tile set's bytes. The
// used regions - connected groups of faces' texture boxes, with a margin - are copied
// into a new, smaller image, shelf-packed, and the texture coordinates moved with them:
// every face samples the same pixels as before (JPEG encoding aside).
// Thread safety: free functions over their arguments; safe to call concurrently.

#include <array>
#include <optional>
#include <vector>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/mesh_soup.hpp"

namespace semanticmesh::io {

struct TextureCropOptions {
  // Pixels kept around each used region: bilinear filtering and the first mipmap
  // levels then sample what they sampled in the whole atlas.
  int margin = 4;
  // Used regions are found on a grid of cells this many pixels wide (faces' boxes
  // marked on it, connected cells joined): coarser is faster, finer crops tighter.
  int cell = 8;
  // Cropped only when the new image has at most this share of the old one's pixels:
  // below that the JPEG generation loss is not worth its few bytes.
  double max_area_share = 0.75;
  int quality = 90;  // JPEG quality of the cropped images
};

// Where each used region goes: source rectangle (x, y, width, height, in pixels, top
// row 0) and its place in the new image.
struct CropRegion {
  int x = 0, y = 0, width = 0, height = 0;
  int to_x = 0, to_y = 0;
};
struct CropPlan {
  int width = 0, height = 0;        // the new image
  std::vector<CropRegion> regions;  // disjoint in the source and in the new image
  std::vector<int> region_of_face;  // per face given, the region holding its corners
};

// The plan for one image of `image_width` x `image_height` sampled by faces whose corner
// texture coordinates are `face_uvs` (OBJ convention: v up from the bottom row). Nothing
// when a coordinate lies outside [0, 1] (a repeating texture cannot be cut), when there
// are no faces, or when the new image would not be smaller than max_area_share of the old.
std::optional<CropPlan> plan_texture_crop(const std::vector<std::array<Vec2, 3>>& face_uvs,
                                          int image_width, int image_height,
                                          const TextureCropOptions& options = {});

// Places `regions` (their width and height; to_x and to_y are set) in one image, `gap`
// pixels apart, and returns its width and height.
std::array<int, 2> shelf_pack(std::vector<CropRegion>& regions, int gap);

// Every texture of `soup` (a file, or bytes it embeds) cut to what its faces use, as
// above: the materials that use it get the new JPEG as texture_bytes (named
// "<stem>_crop.jpg"), their faces new texture coordinates. Textures that cannot be cut
// are left as they are; one that cannot be read or decoded too, with a warning (the GLB
// writer then says what it does with it).
Diagnostics crop_textures(MeshSoup& soup, const TextureCropOptions& options = {});

struct TexturePackOptions {
  int max_size = 4096;  // pixels a side: every WebGL client draws textures this large
  int gap = 2;          // pixels between images, filled with their edges
  int quality = 85;     // JPEG quality of the atlases
};

// The textured materials of `soup` made few: their images (whole) packed into atlases of
// at most max_size a side, their faces' coordinates moved into them, and all materials
// drawing from one atlas replaced by one (a copy of the first, with the atlas) - one
// primitive, so one draw call, where a level of detail merged many buildings' textures.
// Left as they are: materials whose coordinates leave [0, 1] (repeating), images larger
// than max_size, and every texture when one cannot be read or decoded (a warning).
// Returns how many materials were merged into atlases.
size_t pack_textures(MeshSoup& soup, const TexturePackOptions& options, Diagnostics& diagnostics);

}  // namespace semanticmesh::io
