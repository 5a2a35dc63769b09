// libFuzzer target: OBJ text through parse_obj, the parser read_obj uses. Materials are
// not loaded (an `mtllib` line must not make the fuzzer read files), and the base folder
// does not exist. Bad input is a diagnostic: the result is discarded.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "semanticmesh/io/obj.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  semanticmesh::io::ObjReadOptions options;
  options.load_materials = false;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  (void)semanticmesh::io::parse_obj(text, "fuzz.obj", "/nonexistent-fuzz-dir", options);
  return 0;
}
