// libFuzzer target: a tile set's metadata.xml through parse_tileset_metadata, the parser
// read_tileset_metadata uses (XML scanner, SRS and SRSOrigin). The result is discarded.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "semanticmesh/io/tileset_metadata.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  (void)semanticmesh::io::parse_tileset_metadata(text, "metadata.xml");
  return 0;
}
