#include "semanticmesh/io/text_file.hpp"

#include "file_bytes.hpp"

namespace semanticmesh::io {

Diagnostics write_text_file(const std::filesystem::path& path, std::string_view text) {
  return detail::write_file_atomically(path, text);
}

Result<std::string> read_text_file(const std::filesystem::path& path) {
  return detail::read_file_bytes(path);
}

}  // namespace semanticmesh::io
