// `semanticmesh view OUT`: an output folder in the browser. A small HTTP server on
// 127.0.0.1 (cpp-httplib) serves the viewer's page (compiled into the program), the
// CesiumJS build and the folder itself; the page reads tileset.json and report.json from
// it by relative URL, so the folder may be moved or copied anywhere.

#include <httplib.h>
#include <pthread.h>
#include <signal.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <thread>

#include "commands.hpp"
#include "http_files.hpp"
#include "semanticmesh/pipeline/cli.hpp"

namespace semanticmesh::pipeline {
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
  Diagnostics d;
  const fs::path out = a.out;
  std::error_code ec;
  if (!fs::is_directory(out, ec)) {
    d.error(a.out, 0, "not a folder (give the --out folder of `semanticmesh run`)");
  } else if (!fs::is_regular_file(out / "tileset.json", ec)) {
    d.error((out / "tileset.json").string(), 0,
            "not found: the viewer shows 3D Tiles; run `semanticmesh run ... --formats "
            "obj,glb,3dtiles` into this folder");
  } else if (!fs::is_regular_file(out / "report.json", ec)) {
    d.error((out / "report.json").string(), 0,
            "not found: the run did not finish (`semanticmesh run --resume` completes it)");
  }
  const fs::path cesium = cesium_dir(a);
  if (!fs::is_regular_file(cesium / "Cesium.js", ec)) {
    d.error((cesium / "Cesium.js").string(), 0,
            "no CesiumJS build there: scripts/setup installs it (npm package cesium in tools/); "
            "or give --cesium DIR (the package's Build/Cesium folder)");
  }
  if (!a.viewer_dir.empty() && !fs::is_regular_file(fs::path(a.viewer_dir) / "index.html", ec))
    d.error((fs::path(a.viewer_dir) / "index.html").string(), 0, "not found (--viewer-dir)");
  print_diagnostics(d);
  if (d.has_errors()) return kExitInputError;

  ViewerSite site;
  site.out = fs::absolute(out);
  site.cesium = fs::absolute(cesium);
  if (!a.viewer_dir.empty()) site.viewer_dir = fs::absolute(a.viewer_dir);

  // SIGINT and SIGTERM go to one thread that stops the server: a signal handler may not
  // call into it. Blocked before the server starts its threads, so they inherit the mask.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  httplib::Server server;
  // SO_REUSEADDR only: cpp-httplib's default adds SO_REUSEPORT, which lets a second viewer
  // share a port in use and serve half the requests instead of saying so.
  server.set_socket_options([](auto sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
  });
  // No compression: cpp-httplib brotli-compresses text for a browser that accepts it,
  // which on localhost costs far more than it saves (Cesium.js: 10 s instead of 0.1 s).
  // The request is the server's own object; the handler is given it as const.
  server.set_pre_routing_handler([](const httplib::Request& req, httplib::Response&) {
    const_cast<httplib::Request&>(req).headers.erase("Accept-Encoding");
    return httplib::Server::HandlerResponse::Unhandled;
  });
  server.Get(".*", [&site](const httplib::Request& req, httplib::Response& res) {
    ServedFile f = serve(site, req.path);
    res.status = f.status;
    res.set_header("Cache-Control", "no-store");  // a re-run in the same folder shows at once
    res.set_content(std::move(f.body), f.content_type);
    if (f.status == 404 && !req.path.starts_with("/cesium/"))
      std::cerr << "view: not found: " << req.path << "\n";
  });
  const int port = a.port == 0 ? server.bind_to_any_port(a.host)
                               : (server.bind_to_port(a.host, a.port) ? a.port : -1);
  if (port < 0) {
    std::cerr << "error: cannot listen on " << a.host << ":" << a.port
              << " (in use? pick another with --port, or --port 0 for a free one)\n";
    return kExitInputError;
  }
  std::thread stopper([&server, &stop_signals] {
    int signal = 0;
    sigwait(&stop_signals, &signal);
    server.stop();
  });
  std::cout << "viewer: http://" << a.host << ":" << port << "/ (Ctrl-C stops it)" << std::endl;
  const bool served = server.listen_after_bind();
  if (!served) pthread_kill(stopper.native_handle(), SIGTERM);  // stopped by an error
  stopper.join();
  return served ? kExitOk : kExitInputError;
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
                  "program (for working on pipeline/viewer/)");
  cmd->callback([a, &exit_code] { exit_code = run_view(*a); });
}

}  // namespace semanticmesh::pipeline
