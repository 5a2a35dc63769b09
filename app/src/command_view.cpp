// `semanticmesh view OUT`: an output folder in the browser. A small HTTP server on
// 127.0.0.1 (cpp-httplib) serves the viewer's page (compiled into the program), the
// CesiumJS build and the folder itself; the page reads tileset.json and report.json from
// it by relative URL, so the folder may be moved or copied anywhere.

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>

#include "commands.hpp"
#include "semanticmesh/app/cli.hpp"
#include "semanticmesh/viewer/server.hpp"

namespace semanticmesh::app {
namespace {

namespace fs = std::filesystem;

struct ViewArgs {
  std::string out, host = "127.0.0.1", cesium, viewer_dir;
  int port = 8080;
};

// Where the CesiumJS build is: --cesium, else $SEMANTICMESH_CESIUM_DIR, else the one
// scripts/setup installed for this source tree.
fs::path cesium_dir(const ViewArgs& a) {
  if (!a.cesium.empty()) return a.cesium;
  if (const char* env = std::getenv("SEMANTICMESH_CESIUM_DIR"); env && *env) return env;
  return SEMANTICMESH_CESIUM_DIR;
}

int run_view(const ViewArgs& a) {
  const fs::path out = a.out;
  const fs::path cesium = cesium_dir(a);
  std::optional<fs::path> viewer_dir;
  if (!a.viewer_dir.empty()) viewer_dir = a.viewer_dir;
  const Diagnostics problems = viewer::check_site(out, cesium, viewer_dir);
  print_diagnostics(problems);
  if (problems.has_errors()) return kExitInputError;

  viewer::ServeOptions o;
  o.site.out = fs::absolute(out);
  o.site.cesium = fs::absolute(cesium);
  if (viewer_dir) o.site.viewer_dir = fs::absolute(*viewer_dir);
  o.host = a.host;
  o.port = a.port;
  o.on_listening = [&a](int port) {
    std::cout << "viewer: http://" << a.host << ":" << port << "/ (Ctrl-C stops it)" << std::endl;
  };
  o.on_not_found = [](const std::string& path) {
    std::cerr << "view: not found: " << path << "\n";
  };
  const Diagnostics served = viewer::serve_until_stopped(o);
  print_diagnostics(served);
  return served.has_errors() ? kExitInputError : kExitOk;
}

}  // namespace

void add_view_command(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<ViewArgs>();
  CLI::App* cmd = app.add_subcommand(
      "view",
      "Look at a run's output in the browser: serves OUT (the --out folder of `run --formats "
      "obj,glb,3dtiles`) on 127.0.0.1 with a CesiumJS page - the buildings coloured by "
      "semantic class or with their photo texture, each feature's fusion status and metrics "
      "on a click, the run's report with its rejected placements (a click flies there). "
      "Needs no network. Ctrl-C stops it.");
  cmd->add_option("out", a->out, "the run's output folder (tileset.json, report.json, GLBs)")
      ->required();
  cmd->add_option("--port", a->port, "the port (0: a free one, printed)")->capture_default_str();
  cmd->add_option("--host", a->host, "the address to listen on")->capture_default_str();
  cmd->add_option("--cesium", a->cesium,
                  "the CesiumJS build (the npm package's Build/Cesium folder; default: "
                  "$SEMANTICMESH_CESIUM_DIR, else the one scripts/setup installed)");
  cmd->add_option("--viewer-dir", a->viewer_dir,
                  "serve the viewer's page from this folder instead of the copy built into the "
                  "program (for working on viewer/page/)");
  cmd->callback([a, &exit_code] { exit_code = run_view(*a); });
}

}  // namespace semanticmesh::app
