#pragma once
// Files compiled into the program (internal to viewer): the viewer's page, so that
// `semanticmesh view` works wherever the program is (cmake/EmbedFiles.cmake writes them
// from viewer/page/ at build time).

#include <span>
#include <string_view>

namespace semanticmesh::viewer {

struct EmbeddedFile {
  std::string_view name;  // the file's base name, "index.html"
  std::string_view data;  // its bytes
};

std::span<const EmbeddedFile> embedded_files();

}  // namespace semanticmesh::viewer
