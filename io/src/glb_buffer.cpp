#include "glb_buffer.hpp"

#include <algorithm>
#include <cstring>
#include <limits>

namespace semanticmesh::io::detail {

namespace {

std::vector<unsigned char>& buffer_bytes(tinygltf::Model& model) {
  if (model.buffers.empty()) model.buffers.emplace_back();
  return model.buffers[0].data;
}

}  // namespace

void pad_buffer(tinygltf::Model& model) {
  std::vector<unsigned char>& bytes = buffer_bytes(model);
  bytes.resize((bytes.size() + 7) / 8 * 8, 0);
}

int append_buffer_view(tinygltf::Model& model, const void* data, size_t size, int target) {
  pad_buffer(model);
  std::vector<unsigned char>& bytes = buffer_bytes(model);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = bytes.size();
  view.byteLength = size;
  view.target = target;
  const auto* p = static_cast<const unsigned char*>(data);
  bytes.insert(bytes.end(), p, p + size);
  model.bufferViews.push_back(view);
  return static_cast<int>(model.bufferViews.size()) - 1;
}

int append_float_accessor(tinygltf::Model& model, const std::vector<float>& values,
                          int components) {
  tinygltf::Accessor accessor;
  accessor.bufferView = append_buffer_view(model, values, TINYGLTF_TARGET_ARRAY_BUFFER);
  accessor.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  accessor.type = components == 1   ? TINYGLTF_TYPE_SCALAR
                  : components == 2 ? TINYGLTF_TYPE_VEC2
                                    : TINYGLTF_TYPE_VEC3;
  accessor.count = values.size() / components;
  accessor.minValues.assign(components, std::numeric_limits<double>::infinity());
  accessor.maxValues.assign(components, -std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < values.size(); ++i) {
    const size_t k = i % components;
    // Exactly the stored float values: validators compare min/max with the data.
    accessor.minValues[k] = std::min(accessor.minValues[k], static_cast<double>(values[i]));
    accessor.maxValues[k] = std::max(accessor.maxValues[k], static_cast<double>(values[i]));
  }
  model.accessors.push_back(accessor);
  return static_cast<int>(model.accessors.size()) - 1;
}

int append_index_accessor(tinygltf::Model& model, const std::vector<uint32_t>& indices,
                          uint32_t vertex_count) {
  tinygltf::Accessor accessor;
  accessor.count = indices.size();
  accessor.type = TINYGLTF_TYPE_SCALAR;
  if (vertex_count <= 65535) {  // largest index 65534
    std::vector<uint16_t> narrow(indices.begin(), indices.end());
    accessor.bufferView = append_buffer_view(model, narrow, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    accessor.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
  } else {
    accessor.bufferView = append_buffer_view(model, indices, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    accessor.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  }
  model.accessors.push_back(accessor);
  return static_cast<int>(model.accessors.size()) - 1;
}

}  // namespace semanticmesh::io::detail
