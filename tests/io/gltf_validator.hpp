#pragma once
// Runs the Khronos glTF-Validator (scripts/validate_gltf.mjs on Node.js), and the CityJSON
// schemas (scripts/validate_cityjson.mjs), on a file the tests wrote. scripts/setup installs both,
// so a missing one fails the test - with a message saying to run it - rather than skipping it: a
// skipped check is a check that silently stops happening.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "test_support.hpp"

#ifndef SEMANTICMESH_SOURCE_DIR
#error "SEMANTICMESH_SOURCE_DIR must name the source tree (a compile definition from CMake)"
#endif

namespace semanticmesh::io {

// 'text' for the shell, single quotes inside escaped.
inline std::string shell_quote(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'')
      out += "'\\''";
    else
      out += c;
  }
  out += '\'';
  return out;
}

// A validator script of scripts/ run with Node.js on `file`: its exit status (-1 when it
// could not run), stdout kept beside the file as "<file>.<tag>.json" and stderr as
// "<file>.<tag>.txt" (returned in `summary`, `report`).
struct NodeCheck {
  int status = -1;
  std::string summary, report;
};
inline NodeCheck run_node_check(const std::string& script_name, const std::filesystem::path& file,
                                const std::string& tag) {
  namespace fs = std::filesystem;
  const fs::path script = fs::path(SEMANTICMESH_SOURCE_DIR) / "scripts" / script_name;
  const fs::path report = file.string() + "." + tag + ".json";
  const fs::path summary = file.string() + "." + tag + ".txt";
  const std::string command = "node " + shell_quote(script.string()) + " " +
                              shell_quote(file.string()) + " >" + shell_quote(report.string()) +
                              " 2>" + shell_quote(summary.string());
  const int status = std::system(command.c_str());
  NodeCheck r;
  if (status != -1 && WIFEXITED(status)) r.status = WEXITSTATUS(status);
  r.summary = semanticmesh::testing::read_text(summary);
  r.report = semanticmesh::testing::read_text(report);
  return r;
}

inline bool node_installed() {
  return std::system("command -v node >/dev/null 2>&1") == 0;
}

// Success when the validator reports no errors (warnings and infos are allowed); the
// failure message carries the validator's output. The report is kept beside the file as
// "<file>.validator.json".
inline ::testing::AssertionResult passes_gltf_validator(const std::filesystem::path& file) {
  namespace fs = std::filesystem;
  const fs::path package = fs::path(SEMANTICMESH_SOURCE_DIR) / "tools" / "node_modules" /
                           "gltf-validator" / "package.json";
  if (!node_installed())
    return ::testing::AssertionFailure()
           << "node (Node.js) is not installed, so the glTF validator cannot run: run "
              "scripts/setup";
  if (!fs::exists(package))
    return ::testing::AssertionFailure() << "the Khronos glTF validator is not installed (no "
                                         << package.string() << "): run scripts/setup";
  const NodeCheck r = run_node_check("validate_gltf.mjs", file, "validator");
  if (r.status == 0) {
    // The summary line in the test log: evidence the validator ran, and its counts.
    std::fputs(("glTF validator: " + r.summary).c_str(), stdout);
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "glTF validator on " << file.string() << " (status "
                                       << r.status << "): " << r.summary << "\n"
                                       << r.report;
}

// The CityJSON 2.0.2 schemas (scripts/validate_cityjson.mjs, ajv): nothing when `file`
// is valid, else why not. Status 3 - the schemas are not beside the repository, as in a
// clean clone - is returned as `absent` for the test to skip.
struct CityJsonSchemaCheck {
  bool absent = false;
  ::testing::AssertionResult result = ::testing::AssertionSuccess();
};
inline CityJsonSchemaCheck check_cityjson_schema(const std::filesystem::path& file) {
  CityJsonSchemaCheck c;
  if (!node_installed()) {
    c.result = ::testing::AssertionFailure() << "node is not installed: run scripts/setup";
    return c;
  }
  const NodeCheck r = run_node_check("validate_cityjson.mjs", file, "schema");
  c.absent = r.status == 3;
  if (r.status != 0 && !c.absent)
    c.result = ::testing::AssertionFailure()
               << "CityJSON schemas on " << file.string() << " (status " << r.status
               << "): " << r.summary << "\n"
               << r.report;
  else if (r.status == 0)
    std::fputs(r.summary.c_str(), stdout);
  return c;
}

}  // namespace semanticmesh::io
