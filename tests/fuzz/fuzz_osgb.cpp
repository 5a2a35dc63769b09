// libFuzzer target: OSGB bytes through parse_osgb, the conversion read_osgb_tile applies
// to every file of a tile (OpenSceneGraph's osgb plugin reading from memory, then our
// scene walk, triangulation and texture re-encoding). File children are not followed.
// The result is discarded.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "semanticmesh/io/osgb.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  (void)semanticmesh::io::parse_osgb(bytes, "fuzz.osgb");
  return 0;
}
