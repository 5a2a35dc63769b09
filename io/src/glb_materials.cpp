#include "glb_materials.hpp"

#include <webp/encode.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "glb_buffer.hpp"
#include "material_texture.hpp"
#include "semanticmesh/io/jpeg.hpp"
#include "webp_cache.hpp"

namespace semanticmesh::io::detail {

namespace fs = std::filesystem;

namespace {

// From the file's first bytes, not its name: a misnamed file must not get a wrong type.
const char* image_mime_type(const std::string& bytes) {
  if (bytes.size() >= 3 && static_cast<unsigned char>(bytes[0]) == 0xFF &&
      static_cast<unsigned char>(bytes[1]) == 0xD8 && static_cast<unsigned char>(bytes[2]) == 0xFF)
    return "image/jpeg";
  if (bytes.size() >= 8 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0) return "image/png";
  return nullptr;
}

// The image as lossy WebP (libwebp; deterministic for the same pixels and quality), or
// nothing when it cannot be decoded. Each image is encoded once a process (webp_cache.hpp),
// and one decoded from WebP is written as that WebP.
std::shared_ptr<const std::string> webp_of(const std::string& bytes, int quality,
                                           const std::string& name, Diagnostics& diags) {
  if (auto known = remembered_webp(bytes, quality)) return known;
  Result<ImageRgb> image = decode_image(bytes, name);
  if (!image) {
    for (const Diagnostic& d : image.diagnostics)
      diags.warning(d.file, d.line, d.message + "; embedded as it is, not as WebP");
    return nullptr;
  }
  uint8_t* out = nullptr;
  const size_t size = WebPEncodeRGB(image->pixels.data(), image->width, image->height,
                                    image->width * 3, static_cast<float>(quality), &out);
  if (size == 0 || !out) {
    diags.warning(name, 0, "libwebp could not encode it; embedded as it is, not as WebP");
    return nullptr;
  }
  auto webp = std::make_shared<const std::string>(reinterpret_cast<const char*>(out), size);
  WebPFree(out);
  remember_webp_encoding(bytes, quality, webp);
  return webp;
}

// The glTF texture for a file, or -1 (with a warning) when it cannot be embedded.
int append_texture(tinygltf::Model& model, const fs::path& file, const Material& material,
                   const GlbOptions& options, Diagnostics& diags) {
  // The material's own image (embedded, shared: not copied), else the file's.
  Result<std::shared_ptr<const std::string>> bytes = texture_image(material);
  if (!bytes) {
    for (const Diagnostic& d : bytes.diagnostics)
      diags.warning(
          d.file, d.line,
          d.message + "; material '" + material.name + "' is written without its texture");
    return -1;
  }
  const char* mime = image_mime_type(**bytes);
  if (!mime) {
    diags.warning(file.string(), 0,
                  "not a JPEG or PNG file (the only texture formats glTF allows); material '" +
                      material.name + "' is written without its texture");
    return -1;
  }
  if (model.samplers.empty()) {
    // Linear, mipmapped, repeating: what OBJ viewers do with texture coordinates.
    tinygltf::Sampler sampler;
    sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
    sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
    model.samplers.push_back(sampler);
  }
  std::shared_ptr<const std::string> webp;
  if (options.texture_format == GlbOptions::TextureFormat::Webp)
    webp = webp_of(**bytes, options.texture_quality, file.string(), diags);
  const std::string& embedded = webp ? *webp : **bytes;
  tinygltf::Image image;
  image.name = file.filename().string();
  image.mimeType = webp ? "image/webp" : mime;
  image.bufferView = append_buffer_view(model, embedded.data(), embedded.size());
  model.images.push_back(std::move(image));
  tinygltf::Texture texture;
  texture.sampler = 0;
  const int source = static_cast<int>(model.images.size()) - 1;
  if (webp) {  // no fallback image: the extension is required
    texture.extensions["EXT_texture_webp"] =
        tinygltf::Value(tinygltf::Value::Object{{"source", tinygltf::Value(source)}});
    for (std::vector<std::string>* list : {&model.extensionsUsed, &model.extensionsRequired}) {
      if (std::find(list->begin(), list->end(), "EXT_texture_webp") == list->end())
        list->push_back("EXT_texture_webp");
    }
  } else {
    texture.source = source;
  }
  model.textures.push_back(texture);
  return static_cast<int>(model.textures.size()) - 1;
}

}  // namespace

GlbMaterials append_materials(tinygltf::Model& model, const MeshSoup& soup,
                              const GlbOptions& options, Diagnostics& diags) {
  GlbMaterials out;
  out.index.assign(soup.materials.size(), -1);
  out.textured.assign(soup.materials.size(), false);
  std::vector<bool> used(soup.materials.size(), false);
  for (int32_t m : soup.face_material) {
    if (m != kNone) used[m] = true;
  }
  std::map<std::string, int> texture_of_file;  // a shared atlas is embedded once
  for (size_t m = 0; m < soup.materials.size(); ++m) {
    if (!used[m]) continue;
    const Material& source = soup.materials[m];
    tinygltf::Material material;
    material.name = source.name;
    material.doubleSided = true;  // photogrammetric meshes are not reliably oriented
    material.pbrMetallicRoughness.metallicFactor = 0;
    material.pbrMetallicRoughness.roughnessFactor = 1;
    int texture = -1;
    if (!source.texture.empty() || !source.texture_path.empty()) {
      const fs::path file = texture_file(source);
      auto [it, added] = texture_of_file.try_emplace(file.string(), -1);
      if (added) it->second = append_texture(model, file, source, options, diags);
      texture = it->second;
    }
    if (texture >= 0) {
      material.pbrMetallicRoughness.baseColorTexture.index = texture;
      out.textured[m] = true;
    } else if (source.diffuse) {
      // glTF limits colour factors to [0, 1]; MTL files do not.
      for (int k = 0; k < 3; ++k) {
        const double c = (*source.diffuse)[k];
        material.pbrMetallicRoughness.baseColorFactor[k] =
            std::isfinite(c) ? std::clamp(c, 0.0, 1.0) : 1.0;
      }
    }
    out.index[m] = static_cast<int>(model.materials.size());
    model.materials.push_back(std::move(material));
  }
  return out;
}

}  // namespace semanticmesh::io::detail
