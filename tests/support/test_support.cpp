#include "test_support.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

namespace semanticmesh::testing {

namespace fs = std::filesystem;

TempDir::TempDir() {
  std::string tmpl = (fs::temp_directory_path() / "semanticmesh-test-XXXXXX").string();
  if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
  path_ = tmpl;
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

FileSizeLimit::FileSizeLimit(uint64_t bytes, bool ignore_signal) : ignored_(ignore_signal) {
  rlimit limit{};
  if (::getrlimit(RLIMIT_FSIZE, &limit) != 0) throw std::runtime_error("getrlimit failed");
  old_soft_ = limit.rlim_cur;
  limit.rlim_cur = bytes;
  if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) throw std::runtime_error("setrlimit failed");
  if (ignored_) old_handler_ = std::signal(SIGXFSZ, SIG_IGN);
}

FileSizeLimit::~FileSizeLimit() {
  rlimit limit{};
  ::getrlimit(RLIMIT_FSIZE, &limit);
  limit.rlim_cur = old_soft_;
  ::setrlimit(RLIMIT_FSIZE, &limit);
  if (ignored_) std::signal(SIGXFSZ, old_handler_);
}

HeldLock::HeldLock(const fs::path& file) {
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0 || ::flock(fd_, LOCK_EX | LOCK_NB) != 0) return;
  const std::string pid = std::to_string(::getpid()) + "\n";
  held_ = ::write(fd_, pid.data(), pid.size()) == static_cast<ssize_t>(pid.size());
}

HeldLock::~HeldLock() {
  if (fd_ >= 0) ::close(fd_);
}

const fs::path& shared_output(const std::string& name,
                              const std::function<bool(const fs::path&)>& make) {
  static std::recursive_mutex mutex;            // a make may ask for another shared folder
  static std::map<std::string, fs::path> made;  // this process's, by name
  static TempDir own;                           // without ctest's fixture
  std::lock_guard<std::recursive_mutex> guard(mutex);
  if (const auto it = made.find(name); it != made.end()) return it->second;
  const char* env = std::getenv("SEMANTICMESH_TEST_SHARED");
  const fs::path root = env && *env ? fs::path(env) : own.path();
  fs::create_directories(root);
  // Readable and writable by every user: some tests run the program as nobody.
  fs::permissions(root, fs::perms::all, fs::perm_options::add);
  const fs::path dir = root / name, done = root / (name + ".done");
  // Closed however this ends (a make that throws included): a second flock of the file,
  // even from this process, would wait for it forever.
  struct Lock {
    int fd;
    ~Lock() {
      if (fd >= 0) ::close(fd);
    }
  } lock{::open((root / (name + ".lock")).c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666)};
  if (lock.fd < 0 || ::flock(lock.fd, LOCK_EX) != 0)
    throw std::runtime_error("cannot lock " + dir.string());
  if (!fs::exists(done)) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    fs::permissions(dir, fs::perms::all, fs::perm_options::add);
    if (make(dir)) write_text(done, "");
  }
  const bool ok = fs::exists(done);
  if (!ok) throw std::runtime_error("could not make the shared test folder " + dir.string());
  return made.emplace(name, dir).first->second;
}

const fs::path& shared_district(const std::string& name, const std::vector<std::string>& args) {
  return shared_output(name, [&](const fs::path& dir) {
    std::vector<std::string> command = {"synth", "--out", dir.string()};
    command.insert(command.end(), args.begin(), args.end());
    const CommandResult r = run_semanticmesh(command);
    if (r.exit_code != 0) ADD_FAILURE() << "synth " << dir.string() << ": " << r.err;
    return r.exit_code == 0;
  });
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

MeshSoup grid_soup(int nx, int ny, bool uv, bool groups) {
  MeshSoup s;
  auto id = [nx](int i, int j) { return static_cast<int32_t>(j * (nx + 1) + i); };
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      s.positions.push_back({static_cast<double>(i), static_cast<double>(j), 0.0});
      if (uv) s.texcoords.push_back({static_cast<double>(i) / nx, static_cast<double>(j) / ny});
    }
  }
  int32_t material = kNone;
  if (uv) {
    Material m;
    m.name = "facade";
    m.diffuse = std::array<double, 3>{0.8, 0.7, 0.6};
    m.texture = "facade.jpg";
    s.materials.push_back(m);
    material = 0;
  }
  int32_t wall = kNone, window = kNone;
  if (groups) {
    wall = s.group_index("wall");
    window = s.group_index("window_0001");
  }
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const int32_t g = groups ? (2 * i < nx ? wall : window) : kNone;
      const Tri a{id(i, j), id(i + 1, j), id(i + 1, j + 1)};
      const Tri b{id(i, j), id(i + 1, j + 1), id(i, j + 1)};
      s.add_triangle(a, material, g, uv ? a : Tri{kNone, kNone, kNone});
      s.add_triangle(b, material, g, uv ? b : Tri{kNone, kNone, kNone});
    }
  }
  return s;
}

Placement window_at(double x, double y, const std::string& id) {
  Placement p;
  p.id = id;
  p.component = "window";
  p.centre = {x, y, 0};
  p.normal = {0, 0, 1};
  p.up = {0, 1, 0};
  p.width = 1.2;
  p.height = 1.4;
  return p;
}

std::vector<Placement> placements_of(const std::vector<Placement>& placements,
                                     const std::string& building, const Vec3& origin) {
  std::vector<Placement> local;
  for (Placement p : placements) {
    if (p.building != building) continue;
    for (int k = 0; k < 3; ++k)
      p.centre[k] -= origin[k];
    local.push_back(std::move(p));
  }
  return local;
}

MeshSoup tetrahedron_soup() {
  MeshSoup s;
  s.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (const Tri& t : {Tri{0, 2, 1}, Tri{0, 1, 3}, Tri{1, 2, 3}, Tri{0, 3, 2}})
    s.add_triangle(t);
  return s;
}

MeshSoup non_manifold_edge_soup() {
  MeshSoup s;
  s.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  s.add_triangle({0, 1, 2});
  s.add_triangle({1, 0, 3});
  s.add_triangle({1, 0, 4});
  return s;
}

MeshSoup bowtie_soup() {
  MeshSoup s;
  s.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}};
  s.add_triangle({0, 1, 2});
  s.add_triangle({0, 3, 4});
  return s;
}

fs::path shared_data_dir() {
  const fs::path p(SEMANTICMESH_SHARED_DATA);
  std::error_code ec;
  return fs::is_directory(p, ec) ? p : fs::path();
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "'\\''";
    else
      out += c;
  }
  return out + "'";
}

std::string semanticmesh_command(const std::vector<std::string>& args) {
  std::string cmd = shell_quote(SEMANTICMESH_BINARY);
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict, PR 105329) on "literal" + string.
  for (const auto& a : args) {
    cmd += ' ';
    cmd += shell_quote(a);
  }
  return cmd;
}

CommandResult run_semanticmesh(const std::vector<std::string>& args) {
  return run_shell(semanticmesh_command(args));
}

CommandResult run_shell(const std::string& script) {
  TempDir dir;
  std::string cmd = "{ ";
  cmd += script;
  cmd += "\n} >";
  cmd += shell_quote((dir / "out").string());
  cmd += " 2>";
  cmd += shell_quote((dir / "err").string());
  cmd += " </dev/null";
  const int status = std::system(cmd.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = read_text(dir / "out");
  r.err = read_text(dir / "err");
  return r;
}

namespace {

// What format() starts a diagnostic of `severity` on `file` and `line` with.
std::string diagnostic_prefix(Severity severity, const std::string& file, int64_t line) {
  Diagnostic d;
  d.severity = severity;
  d.file = file;
  d.line = line;
  return format(d);  // "file:line: error: " and no message
}

// `failure` followed by every diagnostic of `d`, one a line.
::testing::AssertionResult listing(::testing::AssertionResult failure, const Diagnostics& d) {
  for (const Diagnostic& x : d)
    failure << "\n  " << format(x);
  return failure;
}

}  // namespace

::testing::AssertionResult has_diagnostic(const Diagnostics& d, Severity severity,
                                          const std::string& file, int64_t line,
                                          const std::string& phrase) {
  for (const Diagnostic& x : d) {
    if (x.severity == severity && x.file == file && x.line == line &&
        x.message.find(phrase) != std::string::npos)
      return ::testing::AssertionSuccess();
  }
  return listing(::testing::AssertionFailure()
                     << "expected \"" << diagnostic_prefix(severity, file, line) << "..." << phrase
                     << "...\" among the " << d.items().size() << " diagnostics:",
                 d);
}

::testing::AssertionResult each_is(const Diagnostics& d, Severity severity, const std::string& file,
                                   int64_t line) {
  const std::string prefix = diagnostic_prefix(severity, file, line);
  bool all = !d.empty();
  for (const Diagnostic& x : d)
    all = all && x.severity == severity && x.file == file && x.line == line;
  if (all) return ::testing::AssertionSuccess();
  return listing(::testing::AssertionFailure() << "expected every diagnostic to start \"" << prefix
                                               << "\", got " << d.items().size() << ":",
                 d);
}

::testing::AssertionResult printed(const CommandResult& r, Severity severity,
                                   const std::string& file, int64_t line,
                                   const std::string& phrase) {
  const std::string prefix = diagnostic_prefix(severity, file, line);
  for (const std::string* text : {&r.err, &r.out}) {
    std::istringstream lines(*text);
    for (std::string l; std::getline(lines, l);) {
      // A progress line is redrawn over with "\r\033[K" (job_printer.cpp) before a message.
      if (const size_t cr = l.rfind('\r'); cr != std::string::npos) l.erase(0, cr + 1);
      if (l.rfind("\033[K", 0) == 0) l.erase(0, 3);
      if (l.rfind(prefix, 0) == 0 && l.find(phrase, prefix.size()) != std::string::npos)
        return ::testing::AssertionSuccess();
    }
  }
  return ::testing::AssertionFailure() << "expected a line \"" << prefix << "..." << phrase
                                       << "...\"; exit code " << r.exit_code << ", stderr:\n"
                                       << r.err << "stdout:\n"
                                       << r.out;
}

::testing::AssertionResult failed_with(const CommandResult& r, int exit_code,
                                       const std::string& file, int64_t line,
                                       const std::string& phrase) {
  if (r.exit_code != exit_code) {
    return ::testing::AssertionFailure()
           << "exit code " << r.exit_code << ", expected " << exit_code << "; stderr:\n"
           << r.err << "stdout:\n"
           << r.out;
  }
  return printed(r, Severity::Error, file, line, phrase);
}

}  // namespace semanticmesh::testing
