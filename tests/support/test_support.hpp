#pragma once
// Shared by the test programs: generated meshes, temporary folders, running the CLI.

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/mesh_soup.hpp"
#include "semanticmesh/core/placement.hpp"

namespace semanticmesh::testing {

// A fresh folder under the system temp dir, removed with everything in it at scope end.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// A folder made once per ctest run and shared by every test (and test process) that asks
// for it by `name`: under $SEMANTICMESH_TEST_SHARED, which ctest's fixture
// `shared_outputs` empties before the first test that needs it (tests/CMakeLists.txt);
// without it (a test program run by hand) under a temporary folder of this process.
// `make` fills the folder and says whether it could; processes asking at once wait for
// the one making it (an flock), and a failed make is tried again by the next asker. What
// is shared must be read only: a test that changes it copies it first.
const std::filesystem::path& shared_output(
    const std::string& name, const std::function<bool(const std::filesystem::path&)>& make);

// `semanticmesh synth --out <shared folder> args...`, shared as above under `name`.
const std::filesystem::path& shared_district(const std::string& name,
                                             const std::vector<std::string>& args);

void write_text(const std::filesystem::path& path, const std::string& text);
std::string read_text(const std::filesystem::path& path);

// A planar nx × ny grid in the z = 0 plane with spacing 1: (nx+1)(ny+1) vertices and
// 2·nx·ny consistently oriented triangles. With `uv`, one texture coordinate per vertex
// (x/nx, y/ny). With `groups`, faces of the left half are "wall" and the right half
// "window_0001"; every face uses material 0 ("facade", texture facade.jpg) when `uv`.
MeshSoup grid_soup(int nx, int ny, bool uv = false, bool groups = false);

// A 1.2 m x 1.4 m "window" placement centred at (x, y) on the z = 0 plane, facing +z, up +y
// (on grid_soup's wall).
Placement window_at(double x, double y, const std::string& id = "w");
// The placements of `building`, their centres made relative to `origin` (a mesh frame's).
std::vector<Placement> placements_of(const std::vector<Placement>& placements,
                                     const std::string& building, const Vec3& origin);

// A closed tetrahedron with outward orientation: 4 vertices, 4 faces.
MeshSoup tetrahedron_soup();
// Three triangles on the edge {0, 1}: one non-manifold edge, 5 vertices.
MeshSoup non_manifold_edge_soup();
// Two triangles meeting only at vertex 0 (a bow tie): one pinched vertex, 5 vertices.
MeshSoup bowtie_soup();

// The process's file-size limit (RLIMIT_FSIZE, what `ulimit -f` sets, here in bytes)
// lowered to `bytes` while in scope, for it and the commands it starts. With
// `ignore_signal` SIGXFSZ is ignored too, so a write of this process past the limit fails
// with EFBIG instead of killing it; leave it false when the write is a command's: an
// ignored signal stays ignored across exec, which would hide whether it ignores it itself.
class FileSizeLimit {
 public:
  FileSizeLimit(uint64_t bytes, bool ignore_signal);
  ~FileSizeLimit();
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;

 private:
  uint64_t old_soft_ = 0;
  bool ignored_ = false;
  void (*old_handler_)(int) = nullptr;
};

// An exclusive flock on `file` (created) holding the test's pid, as a run holds
// OUT/run.lock, until the end of scope; held() says whether it was taken.
class HeldLock {
 public:
  explicit HeldLock(const std::filesystem::path& file);
  ~HeldLock();
  HeldLock(const HeldLock&) = delete;
  HeldLock& operator=(const HeldLock&) = delete;
  bool held() const { return held_; }

 private:
  int fd_ = -1;
  bool held_ = false;
};

// The shared real data folder (../shared/data), or empty when it is absent.
std::filesystem::path shared_data_dir();

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};
// Runs build/bin/semanticmesh with the arguments (each quoted for the shell).
CommandResult run_semanticmesh(const std::vector<std::string>& args);
// The same as a shell command line, for scripts given to run_shell.
std::string semanticmesh_command(const std::vector<std::string>& args);
// Runs a shell script (sh), its stdout and stderr captured, stdin /dev/null.
CommandResult run_shell(const std::string& script);
// 's', with any ' in it escaped: one word for the shell.
std::string shell_quote(const std::string& s);

// --- Which failure: a failure test names the one it expects (issue 22, point 6) ---------
// Whether `d` holds a diagnostic of `severity` naming `file` and `line` (0: one not tied
// to a line) whose message contains `phrase`. When not, the failure lists every
// diagnostic of `d`. Use as EXPECT_TRUE(has_error(r.diagnostics, "a.obj", 7, "not a number")).
::testing::AssertionResult has_diagnostic(const Diagnostics& d, Severity severity,
                                          const std::string& file, int64_t line,
                                          const std::string& phrase);
inline ::testing::AssertionResult has_error(const Diagnostics& d, const std::string& file,
                                            int64_t line, const std::string& phrase) {
  return has_diagnostic(d, Severity::Error, file, line, phrase);
}
inline ::testing::AssertionResult has_warning(const Diagnostics& d, const std::string& file,
                                              int64_t line, const std::string& phrase) {
  return has_diagnostic(d, Severity::Warning, file, line, phrase);
}

// Whether `d` holds diagnostics and every one is of `severity` and names `file` and `line`
// (for a reader that reports all its problems on one file); when not, lists them.
::testing::AssertionResult each_is(const Diagnostics& d, Severity severity, const std::string& file,
                                   int64_t line);

// Whether the command printed (on stderr or stdout) a line "file[:line]: error: ..." (the
// shape of format(), file and line left out when empty or 0) whose message contains
// `phrase`; `severity` Warning looks for "warning: " instead. When not, the failure shows
// what it printed.
::testing::AssertionResult printed(const CommandResult& r, Severity severity,
                                   const std::string& file, int64_t line,
                                   const std::string& phrase);
// Whether the command exited with `exit_code` and printed that error (as `printed`).
::testing::AssertionResult failed_with(const CommandResult& r, int exit_code,
                                       const std::string& file, int64_t line,
                                       const std::string& phrase);

}  // namespace semanticmesh::testing
