#pragma once
// The run journal (internal to pipeline): one JSON object per line, appended once a
// building's or a tile's outputs are in place, so a resumed run knows what is done. A
// line cut short by a crash is ignored on reading; everything before it stands.

#include <cstdio>
#include <filesystem>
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

  // The entries of an existing journal (none when there is no file), in order.
  static std::vector<nlohmann::json> read(const std::filesystem::path& path);

 private:
  explicit Journal(std::FILE* f) : file_(f) {}
  std::FILE* file_ = nullptr;
};

}  // namespace semanticmesh::pipeline
