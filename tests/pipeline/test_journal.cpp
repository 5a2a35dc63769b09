// The run journal's own writes (pipeline/src/journal.hpp): whole lines only, whatever a
// failed write or a crash left, so a resumed run reads every line after them too.

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "journal.hpp"
#include "test_support.hpp"

namespace semanticmesh::pipeline {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::FileSizeLimit;
using testing::read_text;
using testing::TempDir;
using testing::write_text;

std::vector<std::string> ids(const fs::path& path) {
  std::vector<std::string> out;
  Journal::for_each(path,
                    [&](const json& e, uint64_t) { out.push_back(e["id"].get<std::string>()); });
  return out;
}

TEST(Journal, ALineThatCannotBeWrittenLeavesWholeLines) {
  TempDir dir;
  const fs::path path = dir / "journal.jsonl";
  Result<Journal> j = Journal::open(path, false);
  ASSERT_TRUE(j.ok());
  ASSERT_TRUE(j->append({{"id", "a"}}));
  const std::string before = read_text(path);
  {
    // A line larger than what the limit leaves: part of it would fit, none of it stays.
    const FileSizeLimit limit(before.size() + 100, true);
    EXPECT_FALSE(j->append({{"id", "big"}, {"pad", std::string(4000, 'x')}}));
  }
  EXPECT_EQ(read_text(path), before);
  ASSERT_TRUE(j->append({{"id", "b"}}));
  EXPECT_EQ(ids(path), (std::vector<std::string>{"a", "b"}));
}

TEST(Journal, ResumingCutsALineACrashCutShort) {
  TempDir dir;
  const fs::path path = dir / "journal.jsonl";
  write_text(path, "{\"id\":\"a\"}\n{\"id\":\"b\"}\n{\"id\":\"cut sh");
  EXPECT_EQ(Journal::for_each(path, [](const json&, uint64_t) {}), 22u);  // a's and b's lines
  {
    Result<Journal> j = Journal::open(path, true);
    ASSERT_TRUE(j.ok());
    ASSERT_TRUE(j->append({{"id", "c"}}));
  }
  EXPECT_EQ(ids(path), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(read_text(path), "{\"id\":\"a\"}\n{\"id\":\"b\"}\n{\"id\":\"c\"}\n");
}

TEST(Journal, OpeningWithoutKeepStartsAfresh) {
  TempDir dir;
  const fs::path path = dir / "journal.jsonl";
  write_text(path, "{\"id\":\"old\"}\n");
  {
    Result<Journal> j = Journal::open(path, false);
    ASSERT_TRUE(j.ok());
    ASSERT_TRUE(j->append({{"id", "new"}}));
  }
  EXPECT_EQ(ids(path), (std::vector<std::string>{"new"}));
  const Result<Journal> missing = Journal::open(dir / "no/such/journal.jsonl", false);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(format(missing.diagnostics.items().front()).find("no/such/journal.jsonl: error: "),
            std::string::npos);
}

}  // namespace
}  // namespace semanticmesh::pipeline
