// All-or-nothing, durable writes (io/durable_file.hpp, and write_file_atomically through
// write_text_file): the whole file and no .part, or an error naming the file and nothing
// left of the new one. The fsyncs themselves cannot be seen from here; what a failed write
// leaves is tested with a file-size limit (a read-only folder is no test: root writes
// anyway).

#include <gtest/gtest.h>

#include <string>

#include "semanticmesh/io/durable_file.hpp"
#include "semanticmesh/io/text_file.hpp"
#include "test_support.hpp"

namespace semanticmesh::io {
namespace {

namespace fs = std::filesystem;
using testing::FileSizeLimit;
using testing::read_text;
using testing::TempDir;
using testing::write_text;

// `n` bytes that are not all alike, so a truncated copy cannot pass for the whole.
std::string bytes_of(size_t n) {
  std::string s(n, '\0');
  for (size_t i = 0; i < n; ++i)
    s[i] = static_cast<char>('a' + (i * 7 + i / 251) % 26);
  return s;
}

// The first error's text ("file: error: ..."), or "" when there is none.
std::string first_error(const Diagnostics& d) {
  for (const Diagnostic& e : d) {
    if (e.severity == Severity::Error) return format(e);
  }
  return "";
}

TEST(DurableFile, AWriteLeavesTheWholeFileAndNoPart) {
  TempDir dir;
  const std::string text = bytes_of(300000);
  const Diagnostics d = write_text_file(dir / "a.txt", text);
  EXPECT_TRUE(d.empty()) << first_error(d);
  EXPECT_EQ(read_text(dir / "a.txt"), text);
  EXPECT_FALSE(fs::exists(dir / "a.txt.part"));
  // Over an existing file: replaced whole.
  ASSERT_TRUE(write_text_file(dir / "a.txt", "short\n").empty());
  EXPECT_EQ(read_text(dir / "a.txt"), "short\n");
  EXPECT_FALSE(fs::exists(dir / "a.txt.part"));
}

TEST(DurableFile, ACopyLeavesTheWholeFileAndNoPartAndMakesItsFolders) {
  TempDir dir;
  const std::string bytes = bytes_of(200000);
  write_text(dir / "from.bin", bytes);
  const fs::path to = dir / "textures/Data/Tile/t.bin";
  const Diagnostics d = copy_file_atomically(dir / "from.bin", to);
  EXPECT_TRUE(d.empty()) << first_error(d);
  EXPECT_EQ(read_text(to), bytes);
  EXPECT_FALSE(fs::exists(to.string() + ".part"));
  // A stale .part (a crash's) is replaced, not written through: it may be a hard link.
  write_text(dir / "other.bin", "keep me");
  fs::create_hard_link(dir / "other.bin", to.string() + ".part");
  ASSERT_TRUE(copy_file_atomically(dir / "from.bin", to).empty());
  EXPECT_EQ(read_text(dir / "other.bin"), "keep me");
  EXPECT_EQ(read_text(to), bytes);
  EXPECT_FALSE(fs::exists(to.string() + ".part"));
}

TEST(DurableFile, AWriteIntoAMissingFolderNamesTheFile) {
  TempDir dir;
  const fs::path path = dir / "no/such/a.txt";
  const std::string e = first_error(write_text_file(path, "x"));
  EXPECT_EQ(e.rfind(path.string() + ": error: cannot write: No such file or directory", 0), 0u)
      << e;
  EXPECT_FALSE(fs::exists(dir / "no"));
}

TEST(DurableFile, ACopyOfAMissingFileNamesBothAndLeavesNothing) {
  TempDir dir;
  const fs::path to = dir / "t.bin";
  const std::string e = first_error(copy_file_atomically(dir / "missing.bin", to));
  EXPECT_EQ(e.rfind(to.string() + ": error: cannot copy " + (dir / "missing.bin").string(), 0), 0u)
      << e;
  EXPECT_FALSE(fs::exists(to));
  EXPECT_FALSE(fs::exists(to.string() + ".part"));
}

TEST(DurableFile, AWritePastTheFileSizeLimitLeavesTheOldFileAndNoPart) {
  TempDir dir;
  const fs::path path = dir / "big.txt";
  ASSERT_TRUE(write_text_file(path, "the old one\n").empty());
  std::string e;
  {
    const FileSizeLimit limit(64 * 1024, true);
    e = first_error(write_text_file(path, bytes_of(200000)));
  }
  EXPECT_EQ(e.rfind(path.string() + ": error: write failed after ", 0), 0u) << e;
  EXPECT_NE(e.find("File too large"), std::string::npos) << e;
  EXPECT_NE(e.find("ulimit -f"), std::string::npos) << e;  // what to do
  EXPECT_EQ(read_text(path), "the old one\n");
  EXPECT_FALSE(fs::exists(path.string() + ".part"));
}

TEST(DurableFile, ACopyPastTheFileSizeLimitLeavesNothing) {
  TempDir dir;
  write_text(dir / "from.bin", bytes_of(200000));
  const fs::path to = dir / "to.bin";
  std::string e;
  {
    const FileSizeLimit limit(64 * 1024, true);
    e = first_error(copy_file_atomically(dir / "from.bin", to));
  }
  EXPECT_EQ(e.rfind(to.string() + ": error: write failed after ", 0), 0u) << e;
  EXPECT_NE(e.find("File too large"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(to));
  EXPECT_FALSE(fs::exists(to.string() + ".part"));
}

TEST(DurableFile, AStreamedFileIsWholeOrNothing) {
  TempDir dir;
  {
    AtomicFile f(dir / "r.json");
    f.write("{\"a\": ");
    f.write("1}\n");
    EXPECT_FALSE(fs::exists(dir / "r.json"));  // not before commit()
    EXPECT_TRUE(f.commit().empty());
  }
  EXPECT_EQ(read_text(dir / "r.json"), "{\"a\": 1}\n");
  {
    AtomicFile f(dir / "s.json");
    f.write("half of it");
  }  // never committed (an early return): nothing left
  EXPECT_FALSE(fs::exists(dir / "s.json"));
  EXPECT_FALSE(fs::exists(dir / "s.json.part"));
  // A write past the limit: the rest is dropped and commit() says why.
  std::string e;
  {
    const FileSizeLimit limit(64 * 1024, true);
    AtomicFile f(dir / "t.csv");
    for (int i = 0; i < 100; ++i)
      f.write(bytes_of(4096));
    e = first_error(f.commit());
  }
  EXPECT_EQ(e.rfind((dir / "t.csv").string() + ": error: write failed after ", 0), 0u) << e;
  EXPECT_NE(e.find("File too large"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(dir / "t.csv"));
  EXPECT_FALSE(fs::exists(dir / "t.csv.part"));
}

TEST(DurableFile, CreateFoldersMakesEveryLevelOrNamesWhatIsInTheWay) {
  TempDir dir;
  EXPECT_TRUE(create_folders(dir / "a/b/c").empty());
  EXPECT_TRUE(fs::is_directory(dir / "a/b/c"));
  EXPECT_TRUE(create_folders(dir / "a/b/c").empty());  // there already
  write_text(dir / "file", "x");
  const std::string e = first_error(create_folders(dir / "file/sub"));
  EXPECT_EQ(e.rfind((dir / "file").string() +
                        ": error: cannot create the folder: a file of that name is there",
                    0),
            0u)
      << e;
  const std::string s = first_error(sync_folder(dir / "missing"));
  EXPECT_EQ(
      s.rfind((dir / "missing").string() + ": error: cannot make the folder durable (fsync): ", 0),
      0u)
      << s;
}

}  // namespace
}  // namespace semanticmesh::io
