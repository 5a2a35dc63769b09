#pragma once
// District runs in the tests (test_run, test_shards, test_bad_run_inputs): the command
// line of a run on a synthetic district, and comparing run outputs - reports and CSVs
// without their timings, texts that differ shown where they part.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "test_support.hpp"

namespace semanticmesh::testing {

// The district of 9 buildings on 16 tiles of 40 m (buildings cross tile and block
// borders) that the shard and bad-tile tests share, written to `d`.
inline const std::vector<std::string>& nine_buildings_args() {
  static const std::vector<std::string> args = {"--buildings",      "9",  "--tile-size", "40",
                                                "--bad-placements", "0.1"};
  return args;
}
// The nine-building district, made once per ctest run (testing::shared_output).
inline const std::filesystem::path& nine_buildings() {
  return shared_district("nine_buildings", nine_buildings_args());
}

// `run` on the district `synth --out d` wrote, into `out`, then `more`.
inline std::vector<std::string> district_run_args(const std::filesystem::path& d,
                                                  const std::filesystem::path& out,
                                                  const std::vector<std::string>& more = {}) {
  std::vector<std::string> a = {"run",
                                "--tiles",
                                (d / "tiles").string(),
                                "--footprints",
                                (d / "footprints.gpkg").string(),
                                "--placements",
                                (d / "placements.geojson").string(),
                                "--out",
                                out.string()};
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

// `synth --buildings n --bad-placements 0.1` and its uninterrupted two-thread run, made once
// per ctest run (testing::shared_output) and shared by test_run and test_write_failures:
// the district, the run folder, and what the run printed (checked in
// Run.TheReferenceRunCompletesAndSaysItsProgress).
struct SharedRun {
  std::filesystem::path district, out;
  std::string printed, said;  // stdout, stderr
};
inline SharedRun district_with_run(int buildings) {
  const std::string n = std::to_string(buildings);
  const std::filesystem::path& d =
      shared_district("buildings_" + n + "_bad_0.1", {"--buildings", n, "--bad-placements", "0.1"});
  const std::filesystem::path& dir =
      shared_output("buildings_" + n + "_run", [&](const std::filesystem::path& to) {
        const auto r = run_semanticmesh(district_run_args(d, to / "out", {"--threads", "2"}));
        EXPECT_EQ(r.exit_code, 0) << r.err;
        write_text(to / "stdout.txt", r.out);
        write_text(to / "stderr.txt", r.err);
        return r.exit_code == 0;
      });
  return {d, dir / "out", read_text(dir / "stdout.txt"), read_text(dir / "stderr.txt")};
}

// The six-building district and its reference run, which test_run and test_tile_formats
// compare with.
inline const SharedRun& six_buildings() {
  static const SharedRun r = district_with_run(6);
  return r;
}

// The JSON with every "seconds" member removed, at any depth.
inline nlohmann::json without_timings(nlohmann::json j) {
  if (j.is_object()) {
    j.erase("seconds");
    for (auto& [k, v] : j.items())
      v = without_timings(v);
  } else if (j.is_array()) {
    for (auto& v : j)
      v = without_timings(v);
  }
  return j;
}

// Every content of a tileset.json, by uri: its tile, the tile's transform to ECEF (its
// own and its ancestors' composed: tile transforms compound down the tree), and whether
// it is a leaf (a building or a remainder) or a level of detail.
struct TilesetContent {
  nlohmann::json tile;
  std::array<double, 16> to_ecef{};
  bool leaf = false;
};
inline std::map<std::string, TilesetContent> tileset_contents(const nlohmann::json& tileset) {
  std::map<std::string, TilesetContent> out;
  std::function<void(const nlohmann::json&, const std::array<double, 16>&)> walk =
      [&](const nlohmann::json& t, const std::array<double, 16>& above) {
        std::array<double, 16> m = above;
        if (t.contains("transform")) {
          for (int col = 0; col < 4; ++col) {
            for (int row = 0; row < 4; ++row) {
              double v = 0;
              for (int k = 0; k < 4; ++k)
                v += above[k * 4 + row] * t["transform"][col * 4 + k].get<double>();
              m[col * 4 + row] = v;
            }
          }
        }
        if (t.contains("content"))
          out[t["content"]["uri"].get<std::string>()] = {t, m, !t.contains("children")};
        if (t.contains("children")) {
          for (const nlohmann::json& c : t["children"])
            walk(c, m);
        }
      };
  walk(tileset["root"], {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1});
  return out;
}

// Starts `semanticmesh args...`, waits until `journal` holds `lines` lines, kills it with
// SIGKILL (or lets it be, when it finished before).
inline void run_and_kill(std::vector<std::string> args, const std::filesystem::path& journal,
                         size_t lines) {
  args.insert(args.begin(), SEMANTICMESH_BINARY);
  std::vector<char*> argv;
  for (std::string& a : args)
    argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  int status = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    const std::string text = std::filesystem::exists(journal) ? read_text(journal) : "";
    if (static_cast<size_t>(std::count(text.begin(), text.end(), '\n')) >= lines) break;
    if (waitpid(pid, &status, WNOHANG) == pid) return;  // finished before the kill point
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
}

// components.csv without its last column (fuse_seconds).
inline std::string csv_without_timings(const std::filesystem::path& csv) {
  std::string out, line;
  std::ifstream in(csv);
  while (std::getline(in, line)) {
    out += line.substr(0, line.rfind(','));
    out += "\n";
  }
  return out;
}

// Equal texts, or a failure that shows where they part (not both whole texts).
inline void expect_same_text(const std::string& a, const std::string& b, const std::string& what) {
  if (a == b) return;
  size_t i = 0;
  while (i < a.size() && i < b.size() && a[i] == b[i])
    ++i;
  const size_t from = i > 200 ? i - 200 : 0;
  ADD_FAILURE() << what << " differs at byte " << i << ":\n  " << a.substr(from, 300) << "\nvs\n  "
                << b.substr(from, 300);
}

// Everything the run writes but its journal: the same files with the same bytes, and the
// same report and CSV once their timings are left out. A shard's shard.json and an MPI
// run's parts/ are not compared.
inline void expect_same_outputs(const std::filesystem::path& a, const std::filesystem::path& b) {
  // Every file but the journal and the two reports (compared below without timings).
  auto files = [](const std::filesystem::path& root) {
    std::set<std::string> names;
    for (auto it = std::filesystem::recursive_directory_iterator(root);
         it != std::filesystem::recursive_directory_iterator(); ++it) {
      const std::string rel = std::filesystem::relative(it->path(), root).generic_string();
      if (rel == "parts") {
        it.disable_recursion_pending();
        continue;
      }
      if (it->is_regular_file() && rel != "journal.jsonl" && rel != "report.json" &&
          rel != "components.csv" && rel != "shard.json")
        names.insert(rel);
    }
    return names;
  };
  const std::set<std::string> names_a = files(a), names_b = files(b);
  EXPECT_EQ(names_a, names_b);
  EXPECT_TRUE(names_a.count("metadata.xml"));
  for (const std::string& n : names_a) {
    if (names_b.count(n)) {
      EXPECT_TRUE(read_text(a / n) == read_text(b / n)) << n << " differs";
    }
  }
  expect_same_text(without_timings(nlohmann::json::parse(read_text(a / "report.json"))).dump(1),
                   without_timings(nlohmann::json::parse(read_text(b / "report.json"))).dump(1),
                   "report.json");
  expect_same_text(csv_without_timings(a / "components.csv"),
                   csv_without_timings(b / "components.csv"), "components.csv");
}

}  // namespace semanticmesh::testing
