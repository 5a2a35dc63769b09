// The district job as a library (district_job.hpp): what a caller that embeds it gets -
// a typed JobSummary, the errors in it, and what was said through JobEvents - with nothing
// printed and no exit code.

#include <gtest/gtest.h>

#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>

#include "run_outputs.hpp"
#include "semanticmesh/pipeline/district_job.hpp"
#include "test_support.hpp"

namespace semanticmesh {
namespace {

namespace fs = std::filesystem;
using pipeline::JobStatus;
using pipeline::JobSummary;
using pipeline::RunOptions;

RunOptions options_for(const fs::path& d, const fs::path& out) {
  RunOptions o;
  o.tiles.tiles = (d / "tiles").string();
  o.footprints = (d / "footprints.gpkg").string();
  o.placements = (d / "placements.geojson").string();
  o.out = out.string();
  o.threads = 2;
  return o;
}

// What a job said, by kind, as an embedding caller would collect it.
struct Heard {
  std::mutex mutex;
  std::vector<Diagnostic> diagnostics;
  size_t progress = 0, last_progress = 0;
  pipeline::ProgressState last;
  pipeline::JobEvents events() {
    pipeline::JobEvents e;
    e.on_diagnostic = [this](const Diagnostic& d) {
      std::lock_guard<std::mutex> lock(mutex);
      diagnostics.push_back(d);
    };
    e.on_progress = [this](const pipeline::ProgressState& s, bool is_last) {
      std::lock_guard<std::mutex> lock(mutex);
      ++progress;
      last_progress += is_last;
      last = s;
    };
    e.progress_period = std::chrono::milliseconds(20);
    return e;
  }
};

TEST(DistrictJob, ACompleteRunReturnsItsCountsAndSaysItsProgress) {
  testing::TempDir dir;
  const fs::path& d = testing::nine_buildings();
  Heard heard;
  RunOptions o = options_for(d, dir / "out");
  o.events = heard.events();
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  const JobSummary s = pipeline::run_district_job(o);
  EXPECT_EQ(::testing::internal::GetCapturedStdout(), "");  // the library prints nothing
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");

  EXPECT_EQ(s.status, JobStatus::Complete);
  EXPECT_EQ(s.what, "run");
  EXPECT_TRUE(s.final);
  EXPECT_TRUE(s.errors.empty());
  EXPECT_TRUE(s.report_written);
  EXPECT_EQ(s.report, dir / "out" / "report.json");
  const nlohmann::json report = nlohmann::json::parse(testing::read_text(s.report));
  const nlohmann::json& totals = report["totals"];
  EXPECT_EQ(s.placements, totals["placements"].get<size_t>());
  EXPECT_EQ(s.fused, totals["fused"].get<size_t>());
  EXPECT_EQ(s.rejected, totals["rejected"].get<size_t>());
  EXPECT_EQ(s.failed, totals["failed"].get<size_t>());
  EXPECT_EQ(s.buildings, 9u);
  EXPECT_EQ(s.fused + s.rejected + s.failed, s.placements);
  EXPECT_GT(s.rejected, 0u);  // the district's deliberately bad placements
  EXPECT_EQ(s.tiles_not_read_whole, 0u);
  // The progress came, and its last state has everything done.
  EXPECT_EQ(heard.last_progress, 1u);
  EXPECT_EQ(heard.last.label, "run");
  EXPECT_EQ(heard.last.buildings_done, 9u);
  EXPECT_EQ(heard.last.buildings, 9u);
  EXPECT_EQ(heard.last.tiles_done, heard.last.tiles);
  EXPECT_EQ(heard.last.components_done, s.placements);
}

TEST(DistrictJob, InputsThatCannotBeUsedAreNotRunAndTheErrorNamesTheFile) {
  testing::TempDir dir;
  const fs::path& d = testing::nine_buildings();
  Heard heard;
  RunOptions o = options_for(d, dir / "out");
  o.footprints = (dir / "no-such.gpkg").string();
  o.events = heard.events();
  const JobSummary s = pipeline::run_district_job(o);
  EXPECT_EQ(s.status, JobStatus::NotRun);
  EXPECT_TRUE(s.what.empty());
  ASSERT_EQ(s.errors.error_count(), 1u);
  const Diagnostic& e = s.errors.items().front();
  EXPECT_EQ(e.file, o.footprints);
  // The same error went to the events, as it happened.
  ASSERT_EQ(heard.diagnostics.size(), 1u);
  EXPECT_EQ(format(heard.diagnostics.front()), format(e));
  EXPECT_EQ(heard.progress, 0u);  // nothing ran
}

TEST(DistrictJob, ARunWithoutEventsStillReturnsItsErrors) {
  testing::TempDir dir;
  const fs::path& d = testing::nine_buildings();
  RunOptions o = options_for(d, dir / "out");
  o.shard = pipeline::ShardSpec{0, 2};
  const JobSummary first = pipeline::run_district_job(o);
  EXPECT_EQ(first.status, JobStatus::Complete);
  EXPECT_EQ(first.what, "shard 0/2");
  // The same folder again without --resume: refused, the journal named.
  const JobSummary again = pipeline::run_district_job(o);
  EXPECT_EQ(again.status, JobStatus::NotRun);
  ASSERT_EQ(again.errors.error_count(), 1u);
  EXPECT_EQ(again.errors.items().front().file, (dir / "out" / "journal.jsonl").string());
  EXPECT_NE(again.errors.items().front().message.find("add --resume"), std::string::npos);
}

TEST(DistrictJob, MergingShardsThatAreNotOneSetIsABadRequest) {
  testing::TempDir dir;
  const pipeline::JobSummary s =
      pipeline::merge_shards({(dir / "missing").string()}, (dir / "merged").string());
  EXPECT_EQ(s.status, JobStatus::BadRequest);
  ASSERT_EQ(s.errors.error_count(), 1u);
  EXPECT_NE(s.errors.items().front().message.find("no such folder"), std::string::npos)
      << format(s.errors.items().front());
}

}  // namespace
}  // namespace semanticmesh
