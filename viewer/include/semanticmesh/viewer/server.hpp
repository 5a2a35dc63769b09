#pragma once
// `semanticmesh view`'s server: a small HTTP server (cpp-httplib) that serves a ViewerSite
// (http_files.hpp) - the viewer's page, the CesiumJS build and a run's output folder -
// until SIGINT or SIGTERM. Prints nothing: the caller hears through the callbacks.

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/viewer/http_files.hpp"

namespace semanticmesh::viewer {

// Errors when `out` is not a run's output folder the viewer can show (tileset.json and
// report.json), `cesium` holds no CesiumJS build, or `viewer_dir` no index.html; each
// says what to do.
Diagnostics check_site(const std::filesystem::path& out, const std::filesystem::path& cesium,
                       const std::optional<std::filesystem::path>& viewer_dir);

struct ServeOptions {
  ViewerSite site;
  std::string host = "127.0.0.1";
  int port = 8080;                                            // 0: a free one
  std::function<void(int port)> on_listening;                 // bound: the page is at this port
  std::function<void(const std::string& path)> on_not_found;  // a request for no file
};

// Serves until SIGINT or SIGTERM (blocked in the calling thread, so the server's threads
// inherit the mask, and taken by one thread that stops the server). Errors: the address
// cannot be bound, or the server stopped on an error.
Diagnostics serve_until_stopped(const ServeOptions& options);

}  // namespace semanticmesh::viewer
