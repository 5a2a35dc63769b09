#pragma once
// The single binary buffer of a GLB and the bufferViews / accessors into it (internal to
// io). Every view starts at a multiple of 8 bytes: EXT_structural_metadata needs that of
// its property-table views, and one rule for all views is simpler than two (the padding
// costs at most 7 bytes a view).

#include <tiny_gltf.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace semanticmesh::io::detail {

// Appends `size` bytes to buffer 0 (created when missing) as a new bufferView; `target`
// is TINYGLTF_TARGET_ARRAY_BUFFER / _ELEMENT_ARRAY_BUFFER for vertex data, 0 for none.
// Returns the view's index.
int append_buffer_view(tinygltf::Model& model, const void* data, size_t size, int target = 0);

template <class T>
int append_buffer_view(tinygltf::Model& model, const std::vector<T>& values, int target = 0) {
  return append_buffer_view(model, values.data(), values.size() * sizeof(T), target);
}

// Pads buffer 0 to a multiple of 8 bytes, so the GLB's BIN chunk ends on an 8-byte
// boundary as EXT_structural_metadata asks.
void pad_buffer(tinygltf::Model& model);

// A float vertex attribute (VEC2 / VEC3 / SCALAR per `components`) in a view of its own,
// with min and max (glTF requires them for POSITION; they cost little elsewhere).
int append_float_accessor(tinygltf::Model& model, const std::vector<float>& values, int components);

// Triangle indices, UNSIGNED_SHORT when every index is below 65535 (the primitive
// restart value, which glTF forbids in index data), else UNSIGNED_INT.
int append_index_accessor(tinygltf::Model& model, const std::vector<uint32_t>& indices,
                          uint32_t vertex_count);

}  // namespace semanticmesh::io::detail
