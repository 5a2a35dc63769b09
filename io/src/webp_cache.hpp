#pragma once
// WebP images a process has met (internal to io), so that each is converted once: the
// 3D Tiles reader decodes WebP textures to PNG (MeshSoup holds JPEG or PNG), and the
// GLB writer with --texture-format webp encodes textures as WebP - the same tile atlas in
// every building on the tile, and in every level of detail made from those buildings.
// Thread safety: the functions lock; safe to call concurrently.

#include <memory>
#include <string>

namespace semanticmesh::io::detail {

// `png` was decoded from `webp`: writing it as WebP again gives `webp` back (no second
// loss, no second encode).
void remember_webp_source(const std::shared_ptr<const std::string>& png,
                          const std::shared_ptr<const std::string>& webp);
// `webp` is `image` (JPEG or PNG bytes) encoded at `quality`.
void remember_webp_encoding(const std::string& image, int quality,
                            const std::shared_ptr<const std::string>& webp);
// The WebP for `image` at `quality`: the one it was decoded from, else one encoded
// before at that quality; nothing when neither is remembered.
std::shared_ptr<const std::string> remembered_webp(const std::string& image, int quality);
// The PNG `webp` was decoded to before, if it was (remember_webp_source).
std::shared_ptr<const std::string> remembered_png(const std::string& webp);

}  // namespace semanticmesh::io::detail
