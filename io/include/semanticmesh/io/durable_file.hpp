#pragma once
// Files that survive a power loss: written to "<path>.part", made durable (fsync), renamed
// over `path`, and the rename made durable (fsync of the folder). A crash at any point
// leaves the old file or the whole new one, and once a call has returned the file's bytes
// are on disk, so a journal line written after it may claim the file. Every error names
// the file and says why (a full disk, a file-size limit, no access); a failed write leaves
// no .part file behind. Every all-or-nothing writer of io and pipeline goes through here.
// Thread safety: free functions, and one AtomicFile per thread; different paths may be
// written concurrently.

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string_view>

#include "semanticmesh/core/diagnostics.hpp"

namespace semanticmesh::io {

// Makes the entries of `folder` (files created or renamed in it) durable.
Diagnostics sync_folder(const std::filesystem::path& folder);

// Creates `folder` and whichever of its parents are missing, each made durable in its own
// parent, so files later made durable in it cannot vanish with it.
Diagnostics create_folders(const std::filesystem::path& folder);

// Makes the finished file `part` durable, renames it over `path` and makes the rename
// durable. On failure `part` is removed and the error names `path`.
Diagnostics move_into_place(const std::filesystem::path& part, const std::filesystem::path& path);

// `to` becomes a copy of `from` (its folder created when missing) through "<to>.part", all
// or nothing, durable as above.
Diagnostics copy_file_atomically(const std::filesystem::path& from,
                                 const std::filesystem::path& to);

// A file written piece by piece, all or nothing: the pieces go to "<path>.part" and
// commit() puts the whole file in place, durable. Uncommitted (an early return), the .part
// file is removed.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path path);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();

  // After a failed write the rest is dropped, and commit() says why.
  void write(std::string_view bytes);
  // Errors when any write failed or the file cannot be made durable or moved into place;
  // then nothing is left of it. Once only.
  Diagnostics commit();

 private:
  std::filesystem::path path_, part_;
  std::FILE* file_ = nullptr;
  int error_ = 0;  // errno of the first failure
  uint64_t wrote_ = 0;
  bool committed_ = false;
};

}  // namespace semanticmesh::io
