#pragma once
// The run journal (internal to pipeline): one JSON object per line, appended once a
// building's or a tile's outputs are in place, so a resumed run knows what is done. A
// line cut short by a crash is ignored on reading; everything before it stands.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "semanticmesh/core/diagnostics.hpp"

namespace semanticmesh::pipeline {

class Journal {
 public:
  // Opens `path` for appending (truncated first unless `keep`).
  static Result<Journal> open(const std::filesystem::path& path, bool keep);
  Journal(Journal&& other) noexcept;
  Journal& operator=(Journal&&) = delete;
  Journal(const Journal&) = delete;
  ~Journal();

  // Writes one line and flushes it to the kernel: a killed process loses nothing that
  // append() returned from. False when the write failed.
  bool append(const nlohmann::ordered_json& entry);

  // Calls `visit(entry, offset)` for each entry of an existing journal (none when there
  // is no file), in order; `offset` is where its line starts, for read_at().
  static void for_each(const std::filesystem::path& path,
                       const std::function<void(const nlohmann::json&, uint64_t)>& visit);
  // The entry whose line starts at `offset` (null when there is none).
  static nlohmann::json read_at(std::ifstream& in, uint64_t offset);

 private:
  explicit Journal(std::FILE* f) : file_(f) {}
  std::FILE* file_ = nullptr;
};

}  // namespace semanticmesh::pipeline
