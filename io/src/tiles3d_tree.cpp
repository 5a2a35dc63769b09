// tileset.json -> the contents a viewer would draw at a geometric error (read_tiles3d_tree).

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "json_file.hpp"
#include "semanticmesh/io/tiles3d.hpp"

namespace semanticmesh::io {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

enum class Refine { Add, Replace };

// Where we are in the tree, handed down to children.
struct Place {
  std::string tile_path;
  Tiles3dMatrix transform = kTiles3dIdentity;
  Refine refine = Refine::Replace;
  int depth = 0;
};

// "%20" and friends: 3D Tiles uris are URI references.
std::string percent_decode(const std::string& uri) {
  std::string out;
  for (size_t i = 0; i < uri.size(); ++i) {
    const auto hex = [](char c) {
      if (c >= '0' && c <= '9') return c - '0';
      if (c >= 'a' && c <= 'f') return c - 'a' + 10;
      if (c >= 'A' && c <= 'F') return c - 'A' + 10;
      return -1;
    };
    if (uri[i] == '%' && i + 2 < uri.size() && hex(uri[i + 1]) >= 0 && hex(uri[i + 2]) >= 0) {
      out += static_cast<char>(hex(uri[i + 1]) * 16 + hex(uri[i + 2]));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

std::string lower_extension(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

class TreeReader {
 public:
  TreeReader(const Tiles3dReadOptions& options, Tiles3dTree& tree, Diagnostics& d)
      : options_(options), tree_(tree), d_(d) {}

  // One tileset.json; its root placed at `place` (the referring tile's, for external ones).
  void read_file(const fs::path& file, const Place& place, bool top) {
    std::error_code ec;
    const fs::path key = fs::weakly_canonical(file, ec);
    if (open_.count(key.string())) {
      error(file, "",
            "external tile sets refer to each other in a cycle; remove the content "
            "that refers back to this file");
      return;
    }
    Result<json> parsed = detail::read_json_file(file);
    d_.append(parsed.diagnostics);
    if (!parsed) return;
    const json& j = *parsed;
    if (!j.is_object())
      return error(file, "", "expected a tileset.json object, got " + detail::describe(j));
    const auto asset = j.find("asset");
    if (asset == j.end() || !asset->is_object() || !asset->contains("version") ||
        !(*asset)["version"].is_string()) {
      return error(file, "", "no asset.version: not a 3D Tiles tileset.json");
    }
    if (top) tree_.version = (*asset)["version"].get<std::string>();
    if (j.contains("extensionsRequired") && j["extensionsRequired"].is_array()) {
      for (const json& e : j["extensionsRequired"]) {
        if (e == "3DTILES_implicit_tiling") {
          return error(file, "",
                       "implicit tiling (3DTILES_implicit_tiling) is not supported; "
                       "write the tile set with explicit tiles");
        }
      }
    }
    const auto root = j.find("root");
    if (root == j.end() || !root->is_object()) return error(file, "", "no root tile");
    open_.insert(key.string());
    read_tile(file, *root, place, top);
    open_.erase(key.string());
  }

 private:
  void error(const fs::path& file, const std::string& tile, const std::string& what) {
    d_.error(file.string(), 0, tile.empty() ? what : tile + ": " + what);
  }

  bool read_numbers(const fs::path& file, const std::string& tile, const json& value, size_t count,
                    const char* what, double* out) {
    if (!value.is_array() || value.size() != count) {
      error(file, tile,
            std::string(what) + " must be " + std::to_string(count) + " numbers, got " +
                detail::describe(value));
      return false;
    }
    for (size_t k = 0; k < count; ++k) {
      if (!value[k].is_number() || !std::isfinite(value[k].get<double>())) {
        error(file, tile,
              std::string(what) + " number " + std::to_string(k) + " is " +
                  detail::describe(value[k]));
        return false;
      }
      out[k] = value[k].get<double>();
    }
    return true;
  }

  bool read_volume(const fs::path& file, const std::string& tile, const json& value,
                   Tiles3dVolume& v) {
    if (!value.is_object()) {
      error(file, tile, "boundingVolume must be an object, got " + detail::describe(value));
      return false;
    }
    if (value.contains("box")) {
      v.kind = Tiles3dVolume::Kind::Box;
      return read_numbers(file, tile, value["box"], 12, "boundingVolume.box", v.values.data());
    }
    if (value.contains("region")) {
      v.kind = Tiles3dVolume::Kind::Region;
      return read_numbers(file, tile, value["region"], 6, "boundingVolume.region", v.values.data());
    }
    if (value.contains("sphere")) {
      v.kind = Tiles3dVolume::Kind::Sphere;
      return read_numbers(file, tile, value["sphere"], 4, "boundingVolume.sphere", v.values.data());
    }
    error(file, tile, "boundingVolume has no box, region or sphere");
    return false;
  }

  void read_tile(const fs::path& file, const json& t, const Place& parent, bool is_root) {
    const std::string& where = parent.tile_path;
    if (++tree_.tiles > kMaxTiles) {
      if (tree_.tiles == kMaxTiles + 1) error(file, where, "more than 10 million tiles");
      return;
    }
    if (parent.depth > kMaxDepth) return error(file, where, "tiles nested over 1000 deep");
    if (!t.is_object()) return error(file, where, "expected a tile object");
    if (t.contains("implicitTiling") || (t.contains("extensions") && t["extensions"].is_object() &&
                                         t["extensions"].contains("3DTILES_implicit_tiling"))) {
      return error(file, where,
                   "implicit tiling is not supported; write the tile set with "
                   "explicit tiles");
    }
    Place place = parent;
    tree_.max_depth = std::max(tree_.max_depth, place.depth);
    if (t.contains("transform")) {
      Tiles3dMatrix m{};
      if (!read_numbers(file, where, t["transform"], 16, "transform", m.data())) return;
      place.transform = multiply_transforms(parent.transform, m);
    }
    if (t.contains("refine")) {
      const json& r = t["refine"];
      if (r == "ADD" || r == "add") {
        place.refine = Refine::Add;
      } else if (r == "REPLACE" || r == "replace") {
        place.refine = Refine::Replace;
      } else {
        return error(file, where, "refine must be \"ADD\" or \"REPLACE\", got " + r.dump());
      }
    }
    const auto ge = t.find("geometricError");
    if (ge == t.end() || !ge->is_number() || !std::isfinite(ge->get<double>()) ||
        ge->get<double>() < 0) {
      return error(file, where,
                   "geometricError must be a non-negative number, got " +
                       (ge == t.end() ? std::string("none") : detail::describe(*ge)));
    }
    const double error_here = ge->get<double>();
    Tiles3dVolume volume;
    volume.transform = place.transform;
    if (!t.contains("boundingVolume")) return error(file, where, "no boundingVolume");
    if (!read_volume(file, where, t["boundingVolume"], volume)) return;
    if (is_root && tree_.tiles == 1) tree_.root_volume = volume;

    // 1.0 `content` (uri, or the older url), 1.1 `contents` (several).
    std::vector<const json*> contents;
    if (t.contains("content")) contents.push_back(&t["content"]);
    if (t.contains("contents")) {
      if (!t["contents"].is_array()) return error(file, where, "contents must be an array");
      for (const json& c : t["contents"])
        contents.push_back(&c);
    }
    const json* children = nullptr;
    if (t.contains("children")) {
      children = &t["children"];
      if (!children->is_array()) return error(file, where, "children must be an array");
    }
    const bool leaf = !children || children->empty();
    const bool stop = leaf || (options_.geometric_error && error_here <= *options_.geometric_error);
    // The content a viewer draws here: at the cut, or on the way down with ADD.
    const bool draw = stop || place.refine == Refine::Add;

    const fs::path folder = file.parent_path();
    for (size_t k = 0; k < contents.size(); ++k) {
      const json& c = *contents[k];
      if (!c.is_object()) return error(file, where, "content must be an object");
      const json* uri = c.contains("uri") ? &c["uri"] : c.contains("url") ? &c["url"] : nullptr;
      if (!uri || !uri->is_string()) return error(file, where, "content without a uri");
      Tiles3dContent content;
      content.uri = uri->get<std::string>();
      std::string local = content.uri.substr(0, content.uri.find_first_of("?#"));
      if (local.find("://") != std::string::npos) {
        return error(file, where,
                     "content '" + content.uri +
                         "' is remote; only local files are read (download the "
                         "tile set first)");
      }
      content.path = (folder / percent_decode(local)).lexically_normal();
      content.tile_path = where;
      content.transform = place.transform;
      content.volume = volume;
      content.geometric_error = error_here;
      content.depth = place.depth;
      if (c.contains("boundingVolume") &&
          !read_volume(file, where, c["boundingVolume"], content.volume)) {
        return;
      }
      const std::string ext = lower_extension(content.path);
      if (ext == ".json") {
        // An external tile set: its root stands where this tile's children would.
        Place sub = place;
        sub.depth = place.depth + 1;
        sub.tile_path = where + " > " + content.uri + " root";
        read_file(content.path, sub, false);
        continue;
      }
      if (ext == ".pnts" || ext == ".i3dm" || ext == ".cmpt") {
        d_.warning(file.string(), 0,
                   where + ": content '" + content.uri + "' is not a b3dm or glb mesh; skipped",
                   Lost::Geometry);
        continue;
      }
      meshes_errors_.insert(error_here);
      if (!draw) continue;
      // A missing content file is its tile's loss, not the set's: the caller reads it (and
      // says so) when its turn comes, as a missing OBJ tile.
      tree_.contents.push_back(std::move(content));
    }
    if (stop || !children) return;
    for (size_t i = 0; i < children->size(); ++i) {
      Place child = place;
      child.depth = place.depth + 1;
      child.tile_path = where + ".children[" + std::to_string(i) + "]";
      read_tile(file, (*children)[i], child, false);
      if (tree_.tiles > kMaxTiles) return;
    }
  }

 public:
  std::set<double> meshes_errors_;

 private:
  static constexpr size_t kMaxTiles = 10'000'000;
  static constexpr int kMaxDepth = 1000;
  const Tiles3dReadOptions& options_;
  Tiles3dTree& tree_;
  Diagnostics& d_;
  std::set<std::string> open_;  // the tileset.json files being read, for cycles
};

}  // namespace

Result<Tiles3dTree> read_tiles3d_tree(const fs::path& tileset_json_or_folder,
                                      const Tiles3dReadOptions& options) {
  fs::path file = tileset_json_or_folder;
  std::error_code ec;
  if (fs::is_directory(file, ec)) file /= "tileset.json";
  Tiles3dTree tree;
  tree.tileset_json = file;
  Diagnostics d;
  if (options.geometric_error &&
      (!std::isfinite(*options.geometric_error) || *options.geometric_error < 0)) {
    d.error(file.string(), 0, "the geometric error to read at must be a non-negative number");
    return {std::nullopt, std::move(d)};
  }
  try {
    TreeReader reader(options, tree, d);
    Place root;
    root.tile_path = "root";
    reader.read_file(file, root, true);
    tree.geometric_errors.assign(reader.meshes_errors_.rbegin(), reader.meshes_errors_.rend());
  } catch (const std::exception& e) {
    // No exception leaves io; nlohmann and the allocator are the ones that could throw.
    d.error(file.string(), 0, std::string("cannot read the tile set: ") + e.what());
  }
  return make_result(std::move(tree), std::move(d));
}

Tiles3dMatrix multiply_transforms(const Tiles3dMatrix& a, const Tiles3dMatrix& b) {
  Tiles3dMatrix c{};
  for (int col = 0; col < 4; ++col) {
    for (int row = 0; row < 4; ++row) {
      double s = 0;
      for (int k = 0; k < 4; ++k)
        s += a[k * 4 + row] * b[col * 4 + k];
      c[col * 4 + row] = s;
    }
  }
  return c;
}

Vec3 apply_transform(const Tiles3dMatrix& m, const Vec3& p) {
  return {m[0] * p[0] + m[4] * p[1] + m[8] * p[2] + m[12],
          m[1] * p[0] + m[5] * p[1] + m[9] * p[2] + m[13],
          m[2] * p[0] + m[6] * p[1] + m[10] * p[2] + m[14]};
}

}  // namespace semanticmesh::io
