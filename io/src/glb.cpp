#include "semanticmesh/io/glb.hpp"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <optional>
#include <sstream>
#include <string_view>

#include "file_bytes.hpp"
#include "glb_buffer.hpp"
#include "glb_features.hpp"
#include "glb_geometry.hpp"
#include "glb_materials.hpp"
#include "glb_meshopt.hpp"

namespace semanticmesh::io {

namespace fs = std::filesystem;
using detail::GlbFeatures;
using detail::GlbPrimitive;
using detail::GlbTransform;
using Object = tinygltf::Value::Object;
using Array = tinygltf::Value::Array;

namespace {

// Beyond this distance from the anchor a float32 coordinate is off by a millimetre or
// more (its spacing there is 2 mm).
constexpr double kFloatMillimetreRange = 16384.0;

// Well-formed UTF-8 (no overlong forms, surrogates or code points past U+10FFFF).
bool is_utf8(std::string_view s) {
  size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    int extra = 0;
    uint32_t cp = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      extra = 1, cp = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      extra = 2, cp = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      extra = 3, cp = c & 0x07;
    } else {
      return false;
    }
    if (i + extra >= s.size()) return false;  // cut short
    for (int k = 1; k <= extra; ++k) {
      const auto b = static_cast<unsigned char>(s[i + k]);
      if ((b & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (b & 0x3F);
    }
    constexpr uint32_t kMin[4] = {0, 0x80, 0x800, 0x10000};
    if (cp < kMin[extra] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += extra + 1;
  }
  return true;
}

// The text with every non-ASCII byte as '?': safe to put in a message (which may end up
// in a JSON report) when the text itself is not UTF-8.
std::string printable(std::string_view text) {
  std::string out(text);
  for (char& c : out) {
    if (static_cast<unsigned char>(c) >= 0x80) c = '?';
  }
  return out;
}

// Every string goes into the JSON (which must be UTF-8; the serializer throws otherwise)
// and the features' into the property table, whose STRING type is UTF-8 too.
void check_utf8(Diagnostics& diags, const fs::path& path, const std::string& what,
                const std::string& text) {
  if (!is_utf8(text)) {
    std::string message = what;
    message += " '";
    message += printable(text);
    message += "' is not valid UTF-8 text";
    diags.error(path.string(), 0, std::move(message));
  }
}

Diagnostics check_input(const MeshSoup& soup, const fs::path& path, const GlbOptions& options) {
  Diagnostics diags;
  if (const std::string bad = check_invariants(soup); !bad.empty()) {
    diags.error(path.string(), 0, "refusing to write inconsistent mesh data: " + bad);
    return diags;
  }
  if (soup.triangles.empty())
    diags.error(path.string(), 0, "the mesh has no faces: no GLB to write");
  if (options.building_id.empty())
    diags.error(path.string(), 0,
                "no building id given: every feature of the GLB names its building");
  check_utf8(diags, path, "the building id", options.building_id);
  check_utf8(diags, path, "the CRS text", options.crs_text);
  for (const SemanticGroup& g : soup.groups)
    check_utf8(diags, path, "group name", g.name);
  for (const auto& [group, component] : options.component_of_group)
    check_utf8(diags, path, "the component of group '" + printable(group) + "'", component);
  if (!options.group_features.empty() && options.group_features.size() != soup.groups.size()) {
    diags.error(path.string(), 0,
                std::to_string(options.group_features.size()) + " group features for " +
                    std::to_string(soup.groups.size()) + " groups: one each, or none");
  }
  for (const GlbGroupFeature& f : options.group_features) {
    check_utf8(diags, path, "a feature's building id", f.building_id);
    check_utf8(diags, path, "a feature's component", f.component);
  }
  for (const Material& m : soup.materials) {
    check_utf8(diags, path, "material name", m.name);
    check_utf8(diags, path, "the texture of material '" + printable(m.name) + "'", m.texture);
    check_utf8(diags, path, "the texture path of material '" + printable(m.name) + "'",
               m.texture_path.string());
  }
  for (const Tri& t : soup.triangles) {
    for (int32_t v : t) {
      const Vec3& p = soup.positions[v];
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
        diags.error(path.string(), 0,
                    "vertex " + std::to_string(v + 1) + " has a non-finite coordinate");
        return diags;
      }
    }
  }
  for (const Tri& t : soup.triangle_texcoords) {
    for (int32_t v : t) {
      if (v != kNone &&
          (!std::isfinite(soup.texcoords[v][0]) || !std::isfinite(soup.texcoords[v][1]))) {
        diags.error(path.string(), 0,
                    "texture coordinate " + std::to_string(v + 1) + " is not finite");
        return diags;
      }
    }
  }
  return diags;
}

tinygltf::Value numbers(const double* v, size_t n) {
  Array out;
  for (size_t i = 0; i < n; ++i)
    out.emplace_back(v[i]);
  return tinygltf::Value(std::move(out));
}

// What places the building on the globe, for readers of the GLB alone.
tinygltf::Value scene_extras(const GlbOptions& options) {
  Object extras{{"building_id", tinygltf::Value(options.building_id)},
                {"origin", numbers(options.origin.data(), 3)},
                {"enu_anchor", numbers(options.enu_origin_local.data(), 3)},
                {"enu_rotation", numbers(options.enu_rotation.data(), 9)}};
  if (!options.crs_text.empty()) extras.emplace("crs", tinygltf::Value(options.crs_text));
  return tinygltf::Value(std::move(extras));
}

uint32_t get_u32(const std::string& s, size_t at) {
  uint32_t v = 0;
  for (int k = 3; k >= 0; --k)
    v = (v << 8) | static_cast<unsigned char>(s[at + k]);
  return v;
}

void put_u32(std::string& s, size_t at, uint32_t v) {
  for (int k = 0; k < 4; ++k)
    s[at + k] = static_cast<char>((v >> (8 * k)) & 0xFF);
}

// tinygltf pads the JSON chunk to 4 bytes. EXT_structural_metadata wants the BIN chunk on
// an 8-byte boundary of the file (64-bit property values are read in place), so spaces are
// added until the JSON chunk ends at a multiple of 8 - the header is 20 bytes, so 0 or 4.
bool align_bin_chunk(std::string& glb) {
  if (glb.size() < 20 || glb.compare(0, 4, "glTF") != 0 || get_u32(glb, 8) != glb.size())
    return false;
  const uint32_t json_length = get_u32(glb, 12);
  const size_t json_end = 20 + static_cast<size_t>(json_length);
  if (json_end > glb.size()) return false;
  if (json_end % 8 == 0) return true;
  const size_t pad = 8 - json_end % 8;
  glb.insert(json_end, pad, ' ');
  put_u32(glb, 12, json_length + static_cast<uint32_t>(pad));
  put_u32(glb, 8, static_cast<uint32_t>(glb.size()));
  return true;
}

// The whole model: property table, materials, one node with one mesh.
tinygltf::Model build_model(const MeshSoup& soup, const GlbOptions& options,
                            const GlbFeatures& features, const GlbTransform& transform,
                            const fs::path& path, Diagnostics& diags,
                            std::vector<detail::MeshoptView>& meshopt_views) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "SemanticMesh";
  model.extensionsUsed = {"EXT_mesh_features", "EXT_structural_metadata"};
  model.extensions["EXT_structural_metadata"] = detail::structural_metadata(model, features);

  const detail::GlbMaterials materials = detail::append_materials(model, soup, options, diags);
  const std::vector<GlbPrimitive> primitives =
      detail::build_primitives(soup, features.of_face, transform, materials.textured);

  size_t without_uv = 0;
  double farthest = 0;
  for (const GlbPrimitive& p : primitives) {
    without_uv += p.corners_without_uv;
    for (float x : p.positions)
      farthest = std::max(farthest, std::abs(static_cast<double>(x)));
  }
  if (without_uv > 0)
    diags.warning(path.string(), 0,
                  std::to_string(without_uv) +
                      " face corners without texture coordinates, in primitives that need them, "
                      "were given (0, 0)");
  if (farthest > kFloatMillimetreRange)
    diags.warning(path.string(), 0,
                  "positions reach " + std::to_string(static_cast<long long>(farthest)) +
                      " m from the ENU anchor, where float32 keeps less than a millimetre; "
                      "anchor the frame nearer the building");

  // One mesh, one primitive per material: a draw call each in a client. What each feature
  // is stays in the property table, and for plain glTF readers in the mesh's extras
  // (`features`, indexed by _FEATURE_ID_0).
  tinygltf::Mesh mesh;
  mesh.name = options.building_id;
  const bool meshopt = options.compression == GlbOptions::Compression::Meshopt;
  const detail::Quantization grid = detail::quantization_of(primitives);
  for (const GlbPrimitive& p : primitives) {
    mesh.primitives.push_back(
        detail::append_primitive(model, p, p.material == kNone ? -1 : materials.index[p.material],
                                 meshopt ? &grid : nullptr, &meshopt_views));
  }
  if (meshopt) {
    for (const char* e : {"KHR_mesh_quantization"}) {
      model.extensionsUsed.push_back(e);
      model.extensionsRequired.push_back(e);
    }
  }
  tinygltf::Value::Array feature_extras;
  for (const detail::GlbFeature& f : features.features)
    feature_extras.push_back(detail::feature_extras(f));
  mesh.extras = tinygltf::Value(Object{{"features", tinygltf::Value(std::move(feature_extras))}});
  model.meshes.push_back(std::move(mesh));
  tinygltf::Node root;
  root.name = options.building_id;
  root.mesh = 0;
  root.extras = tinygltf::Value(Object{{"building_id", tinygltf::Value(options.building_id)}});
  if (meshopt) {  // undoes the quantization: p = origin + step * q
    root.translation = {grid.origin[0], grid.origin[1], grid.origin[2]};
    root.scale = {grid.step, grid.step, grid.step};
  }
  model.nodes.push_back(std::move(root));

  tinygltf::Scene scene;
  scene.name = options.building_id;
  scene.nodes = {static_cast<int>(model.nodes.size()) - 1};
  scene.extras = scene_extras(options);
  model.scenes.push_back(std::move(scene));
  model.defaultScene = 0;
  detail::pad_buffer(model);
  return model;
}

}  // namespace

Diagnostics write_glb(const MeshSoup& given, const fs::path& path, const GlbOptions& options) {
  Diagnostics diags = check_input(given, path, options);
  if (diags.has_errors()) return diags;
  std::optional<MeshSoup> cropped;
  if (options.crop_textures) {
    cropped = given;
    diags.append(crop_textures(*cropped, options.crop));
  }
  const MeshSoup& soup = cropped ? *cropped : given;
  const std::optional<GlbTransform> transform =
      GlbTransform::create(options.enu_origin_local, options.enu_rotation);
  if (!transform) {
    diags.error(path.string(), 0,
                "the ENU rotation is singular or not finite (or the anchor is not finite)");
    return diags;
  }
  const GlbFeatures features = detail::collect_features(soup, options);
  if (features.features.size() > (1u << 24)) {
    diags.error(path.string(), 0,
                std::to_string(features.features.size()) +
                    " semantic groups: float feature ids hold at most 2^24");
    return diags;
  }

  std::string glb;
  std::vector<detail::MeshoptView> meshopt_views;
  try {
    tinygltf::Model model =
        build_model(soup, options, features, *transform, path, diags, meshopt_views);
    if (model.buffers[0].data.size() >= std::numeric_limits<uint32_t>::max()) {
      diags.error(path.string(), 0,
                  "the binary data is " + std::to_string(model.buffers[0].data.size()) +
                      " bytes, over the 4 GiB a GLB can hold");
      return diags;
    }
    std::ostringstream out;
    tinygltf::TinyGLTF writer;
    // Written to memory, then to disk by write_file_atomically: tinygltf's own file
    // writer reports no write errors, and this way the file appears only when complete.
    if (!writer.WriteGltfSceneToStream(&model, out, /*prettyPrint=*/false,
                                       /*writeBinary=*/true)) {
      diags.error(path.string(), 0, "tinygltf could not serialise the model");
      return diags;
    }
    glb = std::move(out).str();
  } catch (const std::exception& e) {
    diags.error(path.string(), 0, std::string("cannot serialise the glTF model: ") + e.what());
    return diags;
  }
  if (!align_bin_chunk(glb)) {
    diags.error(path.string(), 0,
                "the serialised GLB is malformed or over 4 GiB (internal error: please report it)");
    return diags;
  }
  if (options.compression == GlbOptions::Compression::Meshopt) {
    Result<std::string> packed = detail::meshopt_pack(glb, meshopt_views, path.string());
    if (!packed) {
      diags.append(packed.diagnostics);
      return diags;
    }
    glb = std::move(*packed);
  }
  diags.append(detail::write_file_atomically(path, glb));
  return diags;
}

}  // namespace semanticmesh::io
