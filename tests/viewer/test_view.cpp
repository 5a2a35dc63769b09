// `semanticmesh view`: the server as a browser meets it - the compiled-in page, the
// CesiumJS build and the output folder over HTTP on 127.0.0.1, nothing outside them, a
// clean stop on SIGTERM, and clear refusals. (The page itself runs in Chromium in the
// e2e suite: tests/e2e/check_viewer.mjs.)

#include <gtest/gtest.h>
#include <httplib.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "test_support.hpp"

extern char** environ;

namespace semanticmesh {
namespace {

namespace fs = std::filesystem;
using testing::failed_with;
using testing::read_text;
using testing::run_semanticmesh;
using testing::TempDir;
using testing::write_text;

// `semanticmesh view ARGS --port 0` in the background: its port, read from the line it
// prints, and a stop that sends SIGTERM and returns the exit status.
class ViewServer {
 public:
  explicit ViewServer(std::vector<std::string> args) {
    int out[2];
    EXPECT_EQ(pipe(out), 0);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, out[1], 1);
    posix_spawn_file_actions_addclose(&actions, out[0]);
    std::vector<std::string> argv{SEMANTICMESH_BINARY, "view"};
    argv.insert(argv.end(), args.begin(), args.end());
    argv.insert(argv.end(), {"--port", "0"});
    std::vector<char*> c_argv;
    for (std::string& a : argv)
      c_argv.push_back(a.data());
    c_argv.push_back(nullptr);
    EXPECT_EQ(posix_spawn(&pid_, SEMANTICMESH_BINARY, &actions, nullptr, c_argv.data(), environ),
              0);
    posix_spawn_file_actions_destroy(&actions);
    close(out[1]);
    // "viewer: http://127.0.0.1:PORT/ (Ctrl-C stops it)"
    char c;
    while (read(out[0], &c, 1) == 1 && c != '\n')
      line_ += c;
    close(out[0]);
    const size_t colon = line_.rfind(':');
    if (line_.starts_with("viewer: http://127.0.0.1:") && colon != std::string::npos)
      port_ = std::stoi(line_.substr(colon + 1));
  }
  ~ViewServer() {
    if (pid_ > 0) stop();
  }
  int port() const { return port_; }
  const std::string& line() const { return line_; }
  int stop() {
    kill(pid_, SIGTERM);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }

 private:
  pid_t pid_ = -1;
  int port_ = -1;
  std::string line_;
};

// A run folder as `run --formats 3dtiles` leaves it, and a stand-in CesiumJS build.
struct Site {
  TempDir dir;
  Site() {
    fs::create_directories(dir / "run/buildings");
    fs::create_directories(dir / "cesium/Workers");
    write_text(dir / "run/tileset.json", R"({"asset":{"version":"1.1"}})");
    write_text(dir / "run/report.json", R"({"totals":{"placements":0}})");
    write_text(dir / "run/buildings/b0001.glb", std::string("glTF\x02\0\0\0", 8));
    write_text(dir / "secret.txt", "outside the folder");
    write_text(dir / "cesium/Cesium.js", "var Cesium = {};");
    write_text(dir / "cesium/Workers/w.js", "// a worker");
  }
  std::vector<std::string> args() const {
    return {(dir / "run").string(), "--cesium", (dir / "cesium").string()};
  }
};

TEST(View, ServesTheBuiltInPageCesiumAndTheOutputFolder) {
  Site site;
  ViewServer server(site.args());
  ASSERT_GT(server.port(), 0) << "printed: " << server.line();
  httplib::Client client("127.0.0.1", server.port());
  const fs::path page = fs::path(SEMANTICMESH_SOURCE_DIR) / "viewer/page";
  auto expect_body = [&](const std::string& path, int status, const std::string& type,
                         const std::string& body) {
    SCOPED_TRACE(path);
    const auto res = client.Get(path);
    ASSERT_TRUE(res) << httplib::to_string(res.error());
    EXPECT_EQ(res->status, status);
    if (!type.empty()) {
      EXPECT_EQ(res->get_header_value("Content-Type"), type);
    }
    if (!body.empty()) {
      EXPECT_TRUE(res->body == body)
          << "the body differs: " << res->body.size() << " bytes, expected " << body.size();
    }
  };
  // The page as compiled in is the page in the source tree, byte for byte.
  expect_body("/", 200, "text/html; charset=utf-8", read_text(page / "index.html"));
  expect_body("/index.html", 200, "text/html; charset=utf-8", read_text(page / "index.html"));
  for (const auto& f : fs::directory_iterator(page)) {
    expect_body("/viewer/" + f.path().filename().string(), 200, "", read_text(f.path()));
  }
  expect_body("/viewer/viewer.js", 200, "text/javascript; charset=utf-8", "");
  expect_body("/cesium/Cesium.js", 200, "text/javascript; charset=utf-8", "var Cesium = {};");
  expect_body("/cesium/Workers/w.js", 200, "", "// a worker");
  expect_body("/tileset.json", 200, "application/json", R"({"asset":{"version":"1.1"}})");
  expect_body("/report.json", 200, "application/json", "");
  expect_body("/buildings/b0001.glb", 200, "model/gltf-binary", std::string("glTF\x02\0\0\0", 8));
  expect_body("/buildings/b0002.glb", 404, "", "");
  expect_body("/viewer/nothing.js", 404, "", "");
  // Nothing outside the three folders, however the path is written.
  expect_body("/../secret.txt", 400, "", "");
  expect_body("/buildings/../../secret.txt", 400, "", "");
  expect_body("/%2e%2e/secret.txt", 400, "", "");
  expect_body("/cesium/../secret.txt", 400, "", "");
  expect_body("/viewer/../report.json", 400, "", "");
  EXPECT_EQ(server.stop(), 0) << "SIGTERM stops it cleanly";
}

TEST(View, AMovedFolderIsServedTheSame) {
  Site site;
  fs::rename(site.dir / "run", site.dir / "moved");
  ViewServer server({(site.dir / "moved").string(), "--cesium", (site.dir / "cesium").string()});
  ASSERT_GT(server.port(), 0) << server.line();
  httplib::Client client("127.0.0.1", server.port());
  const auto res = client.Get("/buildings/b0001.glb");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
}

TEST(View, RefusesWhatItCannotShowAndSaysWhatToDo) {
  Site site;
  const std::string cesium = (site.dir / "cesium").string();
  const fs::path nowhere = site.dir / "nowhere";
  EXPECT_TRUE(failed_with(run_semanticmesh({"view", nowhere.string(), "--cesium", cesium}), 1,
                          nowhere.string(), 0,
                          "not a folder (give the --out folder of `semanticmesh run`)"));
  fs::remove(site.dir / "run/tileset.json");
  EXPECT_TRUE(
      failed_with(run_semanticmesh({"view", (site.dir / "run").string(), "--cesium", cesium}), 1,
                  (site.dir / "run/tileset.json").string(), 0,
                  "not found: the viewer shows 3D Tiles; run `semanticmesh run ... "
                  "--formats obj,glb,3dtiles`"));
  write_text(site.dir / "run/tileset.json", "{}");
  EXPECT_TRUE(failed_with(run_semanticmesh({"view", (site.dir / "run").string(), "--cesium",
                                            (site.dir / "no-cesium").string()}),
                          1, (site.dir / "no-cesium/Cesium.js").string(), 0,
                          "no CesiumJS build there: scripts/setup installs it"));
  // A port in use: not a file's problem, so no file is named.
  ViewServer first(site.args());
  ASSERT_GT(first.port(), 0);
  std::vector<std::string> second{"view"};
  for (const std::string& a : site.args())
    second.push_back(a);
  second.insert(second.end(), {"--port", std::to_string(first.port())});
  EXPECT_TRUE(failed_with(run_semanticmesh(second), 1, "", 0,
                          "cannot listen on 127.0.0.1:" + std::to_string(first.port())));
  EXPECT_EQ(run_semanticmesh({"view", "--help"}).exit_code, 0);
}

}  // namespace
}  // namespace semanticmesh
