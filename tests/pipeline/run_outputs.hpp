#pragma once
// Comparing run outputs (test_run, test_shards): reports and CSVs without their timings,
// and texts that differ shown where they part.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace semanticmesh::testing {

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

}  // namespace semanticmesh::testing
