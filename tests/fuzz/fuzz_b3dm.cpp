// libFuzzer target: 3D Tiles content bytes (b3dm or glb) through parse_tiles3d_content,
// the parser read_tiles3d_content uses (the b3dm container, the GLB container, meshopt
// and Draco decoding, tinygltf, the accessors). The result is discarded.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "semanticmesh/io/tiles3d.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  (void)semanticmesh::io::parse_tiles3d_content(bytes, "fuzz.b3dm");
  return 0;
}
