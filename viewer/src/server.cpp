#include "semanticmesh/viewer/server.hpp"

#include <httplib.h>
#include <pthread.h>
#include <signal.h>

#include <thread>

namespace semanticmesh::viewer {

namespace fs = std::filesystem;

Diagnostics check_site(const fs::path& out, const fs::path& cesium,
                       const std::optional<fs::path>& viewer_dir) {
  Diagnostics d;
  std::error_code ec;
  if (!fs::is_directory(out, ec)) {
    d.error(out.string(), 0, "not a folder (give the --out folder of `semanticmesh run`)");
  } else if (!fs::is_regular_file(out / "tileset.json", ec)) {
    d.error((out / "tileset.json").string(), 0,
            "not found: the viewer shows 3D Tiles; run `semanticmesh run ... --formats "
            "obj,glb,3dtiles` into this folder");
  } else if (!fs::is_regular_file(out / "report.json", ec)) {
    d.error((out / "report.json").string(), 0,
            "not found: the run did not finish (`semanticmesh run --resume` completes it)");
  }
  if (!fs::is_regular_file(cesium / "Cesium.js", ec)) {
    d.error((cesium / "Cesium.js").string(), 0,
            "no CesiumJS build there: scripts/setup installs it (npm package cesium in tools/); "
            "or give --cesium DIR (the package's Build/Cesium folder)");
  }
  if (viewer_dir && !fs::is_regular_file(*viewer_dir / "index.html", ec))
    d.error((*viewer_dir / "index.html").string(), 0, "not found (--viewer-dir)");
  return d;
}

Diagnostics serve_until_stopped(const ServeOptions& o) {
  Diagnostics d;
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
  const ViewerSite& site = o.site;
  server.Get(".*", [&site, &o](const httplib::Request& req, httplib::Response& res) {
    ServedFile f = serve(site, req.path);
    res.status = f.status;
    res.set_header("Cache-Control", "no-store");  // a re-run in the same folder shows at once
    res.set_content(std::move(f.body), f.content_type);
    if (f.status == 404 && !req.path.starts_with("/cesium/") && o.on_not_found)
      o.on_not_found(req.path);
  });
  const int port = o.port == 0 ? server.bind_to_any_port(o.host)
                               : (server.bind_to_port(o.host, o.port) ? o.port : -1);
  if (port < 0) {
    d.error("", 0,
            "cannot listen on " + o.host + ":" + std::to_string(o.port) +
                " (in use? pick another with --port, or --port 0 for a free one)");
    return d;
  }
  std::thread stopper([&server, &stop_signals] {
    int signal = 0;
    sigwait(&stop_signals, &signal);
    server.stop();
  });
  if (o.on_listening) o.on_listening(port);
  const bool served = server.listen_after_bind();
  if (!served) pthread_kill(stopper.native_handle(), SIGTERM);  // stopped by an error
  stopper.join();
  if (!served) d.error("", 0, "the server stopped on an error");
  return d;
}

}  // namespace semanticmesh::viewer
