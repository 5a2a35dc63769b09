// libFuzzer target: placements GeoJSON through parse_placements, the parser
// read_placements uses (nlohmann's parser with our per-feature checks). The result is
// discarded.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "semanticmesh/io/placements.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  (void)semanticmesh::io::parse_placements(text, "placements.geojson");
  return 0;
}
