// Write failures through `run` (issue 21, point 6): a file-size limit (ulimit -f) and a
// full disk leave no partial file, name the file that could not be written, list the
// buildings not written in report.json, and `--resume` with room again finishes with the
// bytes of an uninterrupted run. The full disk is a small tmpfs in a user and mount
// namespace of the test's own (unshare -rm: no root needed where the kernel allows it).

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "run_outputs.hpp"
#include "semanticmesh/io/obj.hpp"
#include "test_support.hpp"

namespace semanticmesh {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::district_run_args;
using testing::expect_same_outputs;
using testing::FileSizeLimit;
using testing::read_text;
using testing::run_semanticmesh;
using testing::semanticmesh_command;
using testing::shell_quote;
using testing::TempDir;

// A synthetic district (`synth --buildings n`) and an uninterrupted run of it, made once.
struct District {
  fs::path dir, reference;
};

// Made once per ctest run (run_outputs.hpp; test_run shares the six buildings).
District make_district(int buildings) {
  const testing::SharedRun r = testing::district_with_run(buildings);
  return {r.district, r.out};
}

const District& six_buildings() {
  static const District d = make_district(6);
  return d;
}

const District& two_buildings() {
  static const District d = make_district(2);
  return d;
}

// Every file under `root` (relative, generic form) with its size.
std::map<std::string, uintmax_t> files_under(const fs::path& root) {
  std::map<std::string, uintmax_t> files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (e.is_regular_file()) files[fs::relative(e.path(), root).generic_string()] = e.file_size();
  }
  return files;
}

bool is_building_obj(const std::string& rel) {
  return rel.starts_with("buildings/") && rel.ends_with(".obj");
}

// The buildings of a run's report, file -> id.
std::map<std::string, std::string> building_files(const fs::path& out) {
  std::map<std::string, std::string> ids;
  const json report = json::parse(read_text(out / "report.json"));
  for (const auto& b : report["buildings"])
    ids[b["file"].get<std::string>()] = b["id"].get<std::string>();
  return ids;
}

// What a failed run left in `out`: no .part file anywhere, every file whole (the bytes
// the uninterrupted run in `reference` wrote), nothing of the buildings in `unwritten`
// (files relative to out), every other building OBJ read back with as many faces as
// report.json says, and the report listing `unwritten`.
void expect_whole_files(const fs::path& out, const fs::path& reference,
                        const std::map<std::string, std::string>& unwritten) {
  for (const auto& [rel, size] : files_under(out)) {
    EXPECT_FALSE(rel.ends_with(".part")) << "a partial file is left: " << rel;
    if (rel == "journal.jsonl" || rel == "report.json" || rel == "components.csv") continue;
    EXPECT_TRUE(read_text(out / rel) == read_text(reference / rel)) << rel << " is not whole";
  }
  const json report = json::parse(read_text(out / "report.json"));
  std::vector<std::string> ids;
  for (const auto& [file, id] : unwritten) {
    ids.push_back(id);
    const fs::path stem = out / fs::path(file).replace_extension();
    for (const char* ext : {".obj", ".mtl", ".glb"})
      EXPECT_FALSE(fs::exists(stem.string() + ext)) << stem.string() << ext;
  }
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(report["totals"]["buildings_not_written"], json(ids));
  std::map<std::string, size_t> faces;
  for (const auto& b : report["buildings"])
    faces[b["file"].get<std::string>()] = b["faces_out"].get<size_t>();
  size_t objs = 0;
  for (const auto& [rel, size] : files_under(out)) {
    if (!is_building_obj(rel)) continue;
    ++objs;
    ASSERT_TRUE(faces.count(rel)) << rel << " is not in report.json";
    const Result<MeshSoup> mesh = io::read_obj(out / rel);
    ASSERT_TRUE(mesh.ok()) << rel;
    EXPECT_EQ(mesh->face_count(), faces[rel]) << rel;
  }
  EXPECT_EQ(objs, faces.size());
}

TEST(WriteFailures, AFileSizeLimitLeavesNoPartialFileAndResumeFinishes) {
  const District& d = six_buildings();
  // The limit: half the largest building's OBJ, well above every file but building OBJs
  // (the journal, the report, the remainders) - so some buildings cannot be written and
  // the rest of the run can.
  uintmax_t largest = 0, others = 0;
  for (const auto& [rel, size] : files_under(d.reference)) {
    uintmax_t& most = is_building_obj(rel) ? largest : others;
    most = std::max(most, size);
  }
  const uintmax_t limit = largest / 2;
  ASSERT_GT(limit, 2 * others) << "the district's files no longer suit this test";
  std::map<std::string, std::string> unwritten;  // file -> building id
  for (const auto& [file, id] : building_files(d.reference)) {
    if (fs::file_size(d.reference / file) > limit) unwritten[file] = id;
  }
  ASSERT_FALSE(unwritten.empty());

  TempDir dir;
  const fs::path out = dir / "out";
  testing::CommandResult r;
  {
    // Only the run meets the limit (and SIGXFSZ as it comes: the program must ignore it).
    const FileSizeLimit fsize(limit, false);
    r = run_semanticmesh(district_run_args(d.dir, out));
  }
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.out.find("run INCOMPLETE"), std::string::npos) << r.out;
  for (const auto& [file, id] : unwritten) {
    EXPECT_NE(r.err.find((out / file).string() + ": error: write failed after "), std::string::npos)
        << r.err;
  }
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
  expect_whole_files(out, d.reference, unwritten);

  // No limit: --resume writes what is missing.
  const auto again = run_semanticmesh(district_run_args(d.dir, out, {"--resume"}));
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("run complete"), std::string::npos) << again.out;
  expect_same_outputs(d.reference, out);
}

// A journal whose first line cannot be written: nothing is run (no building could be
// recorded), and the error says so.
TEST(WriteFailures, AJournalThatCannotBeStartedRunsNothing) {
  const District& d = two_buildings();
  TempDir dir;
  const fs::path out = dir / "out";
  testing::CommandResult r;
  {
    // The lock's pid and the error (the test reads it from a file) fit; the run line not.
    const FileSizeLimit fsize(300, false);
    r = run_semanticmesh(district_run_args(d.dir, out));
  }
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find((out / "journal.jsonl").string() + ": error: cannot write the run journal"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out / "report.json"));
  EXPECT_TRUE(fs::is_empty(out / "buildings"));
}

TEST(WriteFailures, AFullDiskLeavesNoPartialFileAndResumeFinishes) {
  if (testing::run_shell("unshare -rm true").exit_code != 0)
    GTEST_SKIP() << "no user and mount namespaces here (unshare -rm): no small disk to fill";
  const District& d = two_buildings();
  // The disk: halfway between all the files but the largest building (with a page per
  // folder and lock file) and that building, so it never fits and everything else does,
  // whatever the order of the writes.
  const auto page = static_cast<uintmax_t>(::sysconf(_SC_PAGESIZE));
  auto pages = [&](uintmax_t size) { return (size + page - 1) / page * page; };
  std::string largest;
  uintmax_t largest_size = 0, others = 16 * page;
  for (const auto& [rel, size] : files_under(d.reference)) {
    others += pages(size);
    if (is_building_obj(rel) && size > largest_size) {
      largest = rel;
      largest_size = size;
    }
  }
  others -= pages(largest_size);
  ASSERT_LT(others, pages(largest_size)) << "the largest building no longer outweighs the rest";
  const uintmax_t disk_size = (others + pages(largest_size)) / 2;

  // In a namespace of its own: the small disk mounted over `disk`, the run (one thread:
  // one write at a time, so the full disk meets that building only), a copy of what it
  // left, room again, the resumed run and a copy of its outputs.
  TempDir dir;
  const fs::path disk = dir / "disk", out = disk / "out";
  fs::create_directories(disk);
  auto q = [](const fs::path& p) { return shell_quote(p.string()); };
  std::string script =
      "mount -t tmpfs -o size=" + std::to_string(disk_size) + " tmpfs " + q(disk) + " || exit 77\n";
  script += semanticmesh_command(district_run_args(d.dir, out, {"--threads", "1"})) + " >" +
            q(dir / "full.out") + " 2>" + q(dir / "full.err") + "\n";
  script += "echo $? >" + q(dir / "full.rc") + "\ncp -a " + q(out) + " " + q(dir / "full") + "\n";
  script += "mount -o remount,size=1g " + q(disk) + " || exit 78\n";
  script += semanticmesh_command(district_run_args(d.dir, out, {"--resume"})) + " >" +
            q(dir / "again.out") + " 2>" + q(dir / "again.err") + "\n";
  script += "echo $? >" + q(dir / "again.rc") + "\ncp -a " + q(out) + " " + q(dir / "again") + "\n";
  const auto shell = testing::run_shell("unshare -rm sh -c " + shell_quote(script));
  if (shell.exit_code == 77) GTEST_SKIP() << "cannot mount a tmpfs here: " << shell.err;
  ASSERT_EQ(shell.exit_code, 0) << shell.err;

  const std::string err = read_text(dir / "full.err");
  EXPECT_EQ(read_text(dir / "full.rc"), "1\n") << err;
  EXPECT_NE(read_text(dir / "full.out").find("run INCOMPLETE"), std::string::npos);
  EXPECT_NE(err.find((out / largest).string() + ": error: write failed after "), std::string::npos)
      << err;
  EXPECT_NE(err.find("No space left on device"), std::string::npos) << err;
  expect_whole_files(dir / "full", d.reference,
                     {{largest, building_files(d.reference).at(largest)}});

  EXPECT_EQ(read_text(dir / "again.rc"), "0\n") << read_text(dir / "again.err");
  EXPECT_NE(read_text(dir / "again.out").find("run complete"), std::string::npos);
  expect_same_outputs(d.reference, dir / "again");
}

}  // namespace
}  // namespace semanticmesh
