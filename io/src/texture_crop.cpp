#include "semanticmesh/io/texture_crop.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <numeric>
#include <string>
#include <unordered_map>
#include <utility>

#include "material_texture.hpp"
#include "semanticmesh/io/jpeg.hpp"

namespace semanticmesh::io {

namespace fs = std::filesystem;

namespace {

struct PixelBox {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // half-open

  bool overlaps(const PixelBox& o) const {
    return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1;
  }
  void join(const PixelBox& o) {
    x0 = std::min(x0, o.x0), y0 = std::min(y0, o.y0);
    x1 = std::max(x1, o.x1), y1 = std::max(y1, o.y1);
  }
};

int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i)
    i = parent[i] = parent[parent[i]];
  return i;
}

// Connected marked cells, as pixel boxes; `label` gets each marked cell's component.
std::vector<PixelBox> cell_components(const std::vector<uint8_t>& marked, int gw, int gh, int cell,
                                      int width, int height, std::vector<int>& label) {
  std::vector<PixelBox> boxes;
  label.assign(marked.size(), -1);
  std::vector<int> stack;
  for (int start = 0; start < gw * gh; ++start) {
    if (!marked[start] || label[start] >= 0) continue;
    const int id = static_cast<int>(boxes.size());
    PixelBox box{start % gw, start / gw, start % gw + 1, start / gw + 1};  // in cells
    label[start] = id;
    stack.assign(1, start);
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      const int cx = c % gw, cy = c / gw;
      box.join({cx, cy, cx + 1, cy + 1});
      const int next[4][2] = {{cx - 1, cy}, {cx + 1, cy}, {cx, cy - 1}, {cx, cy + 1}};
      for (const auto& n : next) {
        if (n[0] < 0 || n[1] < 0 || n[0] >= gw || n[1] >= gh) continue;
        const int k = n[1] * gw + n[0];
        if (marked[k] && label[k] < 0) {
          label[k] = id;
          stack.push_back(k);
        }
      }
    }
    boxes.push_back({box.x0 * cell, box.y0 * cell, std::min(box.x1 * cell, width),
                     std::min(box.y1 * cell, height)});
  }
  return boxes;
}

}  // namespace

std::array<int, 2> shelf_pack(std::vector<CropRegion>& regions, int gap) {
  // Tallest first, into a width near the square root of the area: within a factor of
  // two of the best packing for rectangles of similar heights, and simple to check.
  std::vector<int> order(regions.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return regions[a].height > regions[b].height; });
  double area = 0;
  int widest = 0;
  for (const CropRegion& r : regions) {
    area += static_cast<double>(r.width + gap) * (r.height + gap);
    widest = std::max(widest, r.width + gap);
  }
  const int shelf_width = std::max(widest, static_cast<int>(std::ceil(std::sqrt(area))));
  int x = 0, y = 0, shelf_height = 0, width = 0;
  for (int k : order) {
    CropRegion& r = regions[k];
    if (x > 0 && x + r.width + gap > shelf_width) {
      y += shelf_height;
      x = 0;
      shelf_height = 0;
    }
    r.to_x = x + gap / 2, r.to_y = y + gap / 2;
    x += r.width + gap;
    shelf_height = std::max(shelf_height, r.height + gap);
    width = std::max(width, x);
  }
  return {width, y + shelf_height};
}

std::optional<CropPlan> plan_texture_crop(const std::vector<std::array<Vec2, 3>>& face_uvs,
                                          int image_width, int image_height,
                                          const TextureCropOptions& options) {
  if (face_uvs.empty() || image_width <= 0 || image_height <= 0) return std::nullopt;
  const int cell = std::max(1, options.cell);
  const int margin = std::max(0, options.margin);
  const int gw = (image_width + cell - 1) / cell, gh = (image_height + cell - 1) / cell;
  std::vector<uint8_t> marked(static_cast<size_t>(gw) * gh, 0);
  std::vector<int> first_cell(face_uvs.size());
  constexpr double kSlack = 1e-6;  // writers round 0 and 1 both ways
  for (size_t f = 0; f < face_uvs.size(); ++f) {
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    for (const Vec2& uv : face_uvs[f]) {
      if (!(uv[0] >= -kSlack && uv[0] <= 1 + kSlack && uv[1] >= -kSlack && uv[1] <= 1 + kSlack))
        return std::nullopt;  // repeats (or is not a number): cannot be cut
      const double px = uv[0] * image_width, py = (1 - uv[1]) * image_height;
      lo[0] = std::min(lo[0], px), hi[0] = std::max(hi[0], px);
      lo[1] = std::min(lo[1], py), hi[1] = std::max(hi[1], py);
    }
    const int x0 = std::clamp(static_cast<int>(std::floor(lo[0])) - margin, 0, image_width - 1);
    const int x1 = std::clamp(static_cast<int>(std::floor(hi[0])) + margin, 0, image_width - 1);
    const int y0 = std::clamp(static_cast<int>(std::floor(lo[1])) - margin, 0, image_height - 1);
    const int y1 = std::clamp(static_cast<int>(std::floor(hi[1])) + margin, 0, image_height - 1);
    for (int cy = y0 / cell; cy <= y1 / cell; ++cy) {
      for (int cx = x0 / cell; cx <= x1 / cell; ++cx)
        marked[static_cast<size_t>(cy) * gw + cx] = 1;
    }
    first_cell[f] = (y0 / cell) * gw + x0 / cell;
  }

  std::vector<int> label;
  std::vector<PixelBox> boxes =
      cell_components(marked, gw, gh, cell, image_width, image_height, label);
  // Components' boxes may overlap (an L-shaped chart's box covers another's): joined
  // until none do, so every pixel is copied once and every face has one region.
  std::vector<int> parent(boxes.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (bool joined = true; joined;) {
    joined = false;
    for (size_t i = 0; i < boxes.size(); ++i) {
      if (find_root(parent, static_cast<int>(i)) != static_cast<int>(i)) continue;
      for (size_t j = i + 1; j < boxes.size(); ++j) {
        if (find_root(parent, static_cast<int>(j)) != static_cast<int>(j)) continue;
        if (!boxes[i].overlaps(boxes[j])) continue;
        boxes[i].join(boxes[j]);
        parent[j] = static_cast<int>(i);
        joined = true;
      }
    }
  }
  std::vector<int> region_of_root(boxes.size(), -1);
  CropPlan plan;
  for (size_t i = 0; i < boxes.size(); ++i) {
    if (find_root(parent, static_cast<int>(i)) != static_cast<int>(i)) continue;
    region_of_root[i] = static_cast<int>(plan.regions.size());
    const PixelBox& b = boxes[i];
    plan.regions.push_back({b.x0, b.y0, b.x1 - b.x0, b.y1 - b.y0, 0, 0});
  }

  const std::array<int, 2> size = shelf_pack(plan.regions, 0);
  plan.width = size[0];
  plan.height = size[1];
  if (static_cast<double>(plan.width) * plan.height >
      options.max_area_share * image_width * image_height)
    return std::nullopt;

  plan.region_of_face.resize(face_uvs.size());
  for (size_t f = 0; f < face_uvs.size(); ++f)
    plan.region_of_face[f] = region_of_root[find_root(parent, label[first_cell[f]])];
  return plan;
}

namespace {

struct TextureUse {
  std::vector<int32_t> materials;  // those that show this image
  std::vector<size_t> faces;       // their faces with all three texture coordinates
};

// The image a material shows, as a key: its embedded bytes, else its file.
std::string texture_key(const Material& m) {
  std::string key;
  if (m.texture_bytes) {
    key = 'b';
    key += std::to_string(reinterpret_cast<uintptr_t>(m.texture_bytes.get()));
  } else if (!m.texture_path.empty() || !m.texture.empty()) {
    key = 'f';
    key += detail::texture_file(m).string();
  }
  return key;
}

ImageRgb copy_regions(const ImageRgb& source, const CropPlan& plan) {
  ImageRgb out(plan.width, plan.height);
  for (const CropRegion& r : plan.regions) {
    for (int row = 0; row < r.height; ++row)
      std::memcpy(out.at(r.to_x, r.to_y + row), source.at(r.x, r.y + row),
                  static_cast<size_t>(r.width) * 3);
  }
  return out;
}

}  // namespace

Diagnostics crop_textures(MeshSoup& soup, const TextureCropOptions& options) {
  Diagnostics diags;
  if (soup.triangle_texcoords.size() != soup.triangles.size() ||
      soup.face_material.size() != soup.triangles.size())
    return diags;  // nothing textured to cut (or not a valid soup: the writer says so)
  // In order of first material, so the texture coordinates appended below come in the
  // same order every run.
  std::vector<TextureUse> uses;
  std::map<std::string, size_t> use_of_key;
  std::vector<int> use_of_material(soup.materials.size(), -1);
  for (size_t m = 0; m < soup.materials.size(); ++m) {
    const std::string key = texture_key(soup.materials[m]);
    if (key.empty()) continue;
    auto [it, added] = use_of_key.try_emplace(key, uses.size());
    if (added) uses.emplace_back();
    uses[it->second].materials.push_back(static_cast<int32_t>(m));
    use_of_material[m] = static_cast<int>(it->second);
  }
  for (size_t f = 0; f < soup.triangles.size(); ++f) {
    const int32_t m = soup.face_material[f];
    if (m == kNone || m < 0 || static_cast<size_t>(m) >= soup.materials.size() ||
        use_of_material[m] < 0)
      continue;
    const Tri& t = soup.triangle_texcoords[f];
    bool whole = true;
    for (int32_t k : t)
      whole = whole && k != kNone && k >= 0 && static_cast<size_t>(k) < soup.texcoords.size();
    if (whole) uses[use_of_material[m]].faces.push_back(f);
  }

  for (const TextureUse& use : uses) {
    if (use.faces.empty()) continue;
    const Material& first = soup.materials[use.materials.front()];
    const fs::path file = detail::texture_file(first);
    Result<std::shared_ptr<const std::string>> read = detail::texture_image(first);
    if (!read) continue;  // the GLB writer says what it does without it
    const std::shared_ptr<const std::string> bytes = *read;
    const std::optional<std::array<int, 2>> size = image_dimensions(*bytes);
    if (!size) continue;
    std::vector<std::array<Vec2, 3>> face_uvs(use.faces.size());
    for (size_t i = 0; i < use.faces.size(); ++i) {
      const Tri& t = soup.triangle_texcoords[use.faces[i]];
      for (int k = 0; k < 3; ++k)
        face_uvs[i][k] = soup.texcoords[t[k]];
    }
    const std::optional<CropPlan> plan =
        plan_texture_crop(face_uvs, (*size)[0], (*size)[1], options);
    if (!plan) continue;
    Result<ImageRgb> image = decode_image(*bytes, file.string());
    // A warning is an alpha channel dropped: kept whole rather than lose it.
    if (!image || !image.diagnostics.empty()) continue;
    Result<std::string> jpeg =
        encode_jpeg(copy_regions(*image, *plan), file.string(), options.quality);
    if (!jpeg) {
      diags.append(jpeg.diagnostics);
      continue;
    }
    auto cropped = std::make_shared<const std::string>(std::move(*jpeg));
    const std::string name = fs::path(first.texture).stem().string() + "_crop.jpg";
    for (int32_t m : use.materials)
      detail::replace_texture(soup.materials[m], cropped, name);
    // Each (coordinate, region) pair once: corners shared within a region stay shared.
    std::unordered_map<int64_t, int32_t> moved;
    const double w = (*size)[0], h = (*size)[1];
    for (size_t i = 0; i < use.faces.size(); ++i) {
      const int r = plan->region_of_face[i];
      const CropRegion& region = plan->regions[r];
      Tri& t = soup.triangle_texcoords[use.faces[i]];
      for (int k = 0; k < 3; ++k) {
        const int64_t key =
            static_cast<int64_t>(t[k]) * static_cast<int64_t>(plan->regions.size()) + r;
        auto [it, added] = moved.try_emplace(key, static_cast<int32_t>(soup.texcoords.size()));
        if (added) {
          const Vec2 uv = soup.texcoords[t[k]];
          const double px = uv[0] * w - region.x + region.to_x;
          const double py = (1 - uv[1]) * h - region.y + region.to_y;
          soup.texcoords.push_back({px / plan->width, 1 - py / plan->height});
        }
        t[k] = it->second;
      }
    }
  }
  return diags;
}

}  // namespace semanticmesh::io

namespace semanticmesh::io {

namespace {

struct PackedImage {
  std::shared_ptr<const std::string> bytes;
  std::string name;                // for diagnostics
  std::vector<int32_t> materials;  // that show it
  int width = 0, height = 0;
};

// The image's pixels at `r`, `gap / 2` more on each side repeating its edge pixels, so
// filtering at the image's border does not pick up its neighbour in the atlas.
void blit_with_edges(ImageRgb& atlas, const ImageRgb& image, const CropRegion& r, int gap) {
  const int pad = gap / 2;
  for (int y = -pad; y < r.height + pad; ++y) {
    const int sy = std::clamp(y, 0, image.height - 1);
    for (int x = -pad; x < r.width + pad; ++x) {
      const int sx = std::clamp(x, 0, image.width - 1);
      const int tx = r.to_x + x, ty = r.to_y + y;
      if (tx < 0 || ty < 0 || tx >= atlas.width || ty >= atlas.height) continue;
      std::memcpy(atlas.at(tx, ty), image.at(sx, sy), 3);
    }
  }
}

}  // namespace

size_t pack_textures(MeshSoup& soup, const TexturePackOptions& options, Diagnostics& diags) {
  if (soup.triangle_texcoords.size() != soup.triangles.size() ||
      soup.face_material.size() != soup.triangles.size())
    return 0;
  // Which materials can go into an atlas: textured, every corner's coordinates in [0, 1].
  const size_t n = soup.materials.size();
  std::vector<uint8_t> used(n, 0), packable(n, 1);
  constexpr double kSlack = 1e-6;
  for (size_t f = 0; f < soup.face_count(); ++f) {
    const int32_t m = soup.face_material[f];
    if (m == kNone || m < 0 || static_cast<size_t>(m) >= n) continue;
    used[m] = 1;
    for (int32_t t : soup.triangle_texcoords[f]) {
      if (t == kNone || t < 0 || static_cast<size_t>(t) >= soup.texcoords.size()) continue;
      const Vec2& uv = soup.texcoords[t];
      if (!(uv[0] >= -kSlack && uv[0] <= 1 + kSlack && uv[1] >= -kSlack && uv[1] <= 1 + kSlack))
        packable[m] = 0;
    }
  }
  std::vector<PackedImage> images;
  std::map<std::string, size_t> image_of_key;
  for (size_t m = 0; m < n; ++m) {
    const std::string key = texture_key(soup.materials[m]);
    if (!used[m] || !packable[m] || key.empty()) continue;
    auto [it, added] = image_of_key.try_emplace(key, images.size());
    if (added) {
      const Material& mat = soup.materials[m];
      PackedImage image;
      image.name = detail::texture_file(mat).string();
      Result<std::shared_ptr<const std::string>> read = detail::texture_image(mat);
      if (!read) return 0;  // the GLB writer says what it does without it
      image.bytes = *read;
      const std::optional<std::array<int, 2>> size = image_dimensions(*image.bytes);
      if (!size) return 0;
      image.width = (*size)[0];
      image.height = (*size)[1];
      images.push_back(std::move(image));
    }
    images[it->second].materials.push_back(static_cast<int32_t>(m));
  }
  // Into bins, in order, each as full as max_size allows.
  std::vector<std::vector<size_t>> bins;
  for (size_t i = 0; i < images.size(); ++i) {
    if (images[i].width + options.gap > options.max_size ||
        images[i].height + options.gap > options.max_size)
      continue;
    auto fits = [&](const std::vector<size_t>& bin) {
      std::vector<CropRegion> regions;
      for (size_t k : bin)
        regions.push_back({0, 0, images[k].width, images[k].height, 0, 0});
      const std::array<int, 2> size = shelf_pack(regions, options.gap);
      return size[0] <= options.max_size && size[1] <= options.max_size;
    };
    if (!bins.empty()) {
      bins.back().push_back(i);
      if (fits(bins.back())) continue;
      bins.back().pop_back();
    }
    bins.push_back({i});
  }

  size_t merged = 0;
  for (const std::vector<size_t>& bin : bins) {
    size_t bin_materials = 0;
    for (size_t k : bin)
      bin_materials += images[k].materials.size();
    if (bin_materials < 2) continue;  // one material already is one draw call
    std::vector<CropRegion> regions;
    for (size_t k : bin)
      regions.push_back({0, 0, images[k].width, images[k].height, 0, 0});
    const std::array<int, 2> size = shelf_pack(regions, options.gap);
    ImageRgb atlas(size[0], size[1]);
    bool whole = true;
    for (size_t j = 0; j < bin.size() && whole; ++j) {
      Result<ImageRgb> image = decode_image(*images[bin[j]].bytes, images[bin[j]].name);
      if (!image || image->width != images[bin[j]].width ||
          image->height != images[bin[j]].height) {
        for (const Diagnostic& d : image.diagnostics)
          diags.warning(d.file, d.line, d.message + "; its level's textures are not packed");
        whole = false;
        break;
      }
      blit_with_edges(atlas, *image, regions[j], options.gap);
    }
    if (!whole) continue;
    const PackedImage& first_image = images[bin.front()];
    Result<std::string> jpeg = encode_jpeg(atlas, first_image.name, options.quality);
    if (!jpeg) {
      diags.append(jpeg.diagnostics);
      continue;
    }
    Material combined = soup.materials[first_image.materials.front()];
    const std::string name = fs::path(combined.texture).stem().string() + "_atlas.jpg";
    combined.name += "_atlas";
    detail::replace_texture(combined, std::make_shared<const std::string>(std::move(*jpeg)), name);
    const auto target = static_cast<int32_t>(soup.materials.size());
    soup.materials.push_back(std::move(combined));
    std::vector<int> region_of_material(soup.materials.size(), -1);
    for (size_t j = 0; j < bin.size(); ++j) {
      for (int32_t m : images[bin[j]].materials)
        region_of_material[m] = static_cast<int>(j);
    }
    std::unordered_map<int64_t, int32_t> moved;  // (coordinate, region) -> new coordinate
    for (size_t f = 0; f < soup.face_count(); ++f) {
      const int32_t m = soup.face_material[f];
      if (m == kNone || m < 0 || region_of_material[m] < 0) continue;
      const int j = region_of_material[m];
      const CropRegion& r = regions[j];
      soup.face_material[f] = target;
      for (int32_t& t : soup.triangle_texcoords[f]) {
        if (t == kNone || t < 0 || static_cast<size_t>(t) >= soup.texcoords.size()) continue;
        const int64_t key = static_cast<int64_t>(t) * static_cast<int64_t>(bin.size()) + j;
        auto [it, added] = moved.try_emplace(key, static_cast<int32_t>(soup.texcoords.size()));
        if (added) {
          const Vec2 uv = soup.texcoords[t];
          const double px = uv[0] * r.width + r.to_x, py = (1 - uv[1]) * r.height + r.to_y;
          soup.texcoords.push_back({px / size[0], 1 - py / size[1]});
        }
        t = it->second;
      }
    }
    merged += bin_materials;
  }
  return merged;
}

}  // namespace semanticmesh::io
