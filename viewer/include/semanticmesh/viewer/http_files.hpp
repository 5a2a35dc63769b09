#pragma once
// What `semanticmesh view` serves, path by path: the viewer's page
// (compiled in, or from a folder while developing it), the CesiumJS build and the output
// folder - nothing outside them. Kept apart from the server so it can be tested alone.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace semanticmesh::viewer {

struct ViewerSite {
  std::filesystem::path out;                        // the output folder, served at /
  std::filesystem::path cesium;                     // the CesiumJS build, at /cesium/
  std::optional<std::filesystem::path> viewer_dir;  // the page from here, not the compiled-in copy
};

struct ServedFile {
  int status = 404;  // 200, 400 (a path that tries to leave its folder) or 404
  std::string content_type;
  std::string body;
};

// `path`: the request's path, already percent-decoded ("/buildings/b0001.glb").
//   /, /index.html     the viewer's index.html
//   /viewer/NAME       the viewer's file NAME
//   /cesium/PATH       PATH in the CesiumJS build
//   anything else      that file in the output folder
ServedFile serve(const ViewerSite& site, std::string_view path);

// By extension: the types a browser needs to run the page and CesiumJS's workers.
std::string content_type_of(const std::filesystem::path& file);

}  // namespace semanticmesh::viewer
