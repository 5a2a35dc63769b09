#pragma once
// Whole-file reads and all-or-nothing writes (internal to io).

#include <filesystem>
#include <string>
#include <string_view>

#include "semanticmesh/core/diagnostics.hpp"

namespace semanticmesh::io::detail {

Result<std::string> read_file_bytes(const std::filesystem::path& path);

// 1-based line of byte offset `pos` in `text`; "\n", "\r\n" and a lone "\r" each end a line.
int64_t line_at(std::string_view text, size_t pos);

// A read-only view of a whole file, memory-mapped (no copy, pages come from the page
// cache). Falls back to reading into memory where mapping is impossible (pipes, /proc).
class MappedFile {
 public:
  static Result<MappedFile> open(const std::filesystem::path& path);
  MappedFile(MappedFile&& other) noexcept;
  MappedFile& operator=(MappedFile&&) = delete;
  MappedFile(const MappedFile&) = delete;
  ~MappedFile();
  std::string_view bytes() const { return {data_, size_}; }

 private:
  MappedFile() = default;
  const char* data_ = nullptr;
  size_t size_ = 0;
  bool mapped_ = false;
  std::string fallback_;
};

// Writes to "<path>.part" and renames it over `path` only when every byte is on disk
// (fsync of the file, then of its folder: io/durable_file.hpp); on failure the partial
// file is removed and the error says why (disk full, a file-size limit, no access).
Diagnostics write_file_atomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace semanticmesh::io::detail
