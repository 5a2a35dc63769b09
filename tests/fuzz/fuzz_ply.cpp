// libFuzzer target: PLY bytes (ascii or binary) through parse_ply, the parser read_ply
// uses (our header checks, then CGAL's reader). The result is discarded.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "semanticmesh/io/ply_off.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  (void)semanticmesh::io::parse_ply(bytes, "fuzz.ply");
  return 0;
}
