#pragma once
// Runs the Khronos glTF-Validator (scripts/validate_gltf.mjs on Node.js) on a file the
// tests wrote. scripts/setup installs both, so a missing one fails the test - with a
// message saying to run it - rather than skipping it: a skipped check is a check that
// silently stops happening.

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

// Success when the validator reports no errors (warnings and infos are allowed); the
// failure message carries the validator's output. The report is kept beside the file as
// "<file>.validator.json".
inline ::testing::AssertionResult passes_gltf_validator(const std::filesystem::path& file) {
  namespace fs = std::filesystem;
  const fs::path source(SEMANTICMESH_SOURCE_DIR);
  const fs::path script = source / "scripts" / "validate_gltf.mjs";
  const fs::path package = source / "tools" / "node_modules" / "gltf-validator" / "package.json";
  if (std::system("command -v node >/dev/null 2>&1") != 0)
    return ::testing::AssertionFailure()
           << "node (Node.js) is not installed, so the glTF validator cannot run: run "
              "scripts/setup";
  if (!fs::exists(package))
    return ::testing::AssertionFailure() << "the Khronos glTF validator is not installed (no "
                                         << package.string() << "): run scripts/setup";
  const fs::path report = file.string() + ".validator.json";
  const fs::path summary = file.string() + ".validator.txt";
  const std::string command = "node " + shell_quote(script.string()) + " " +
                              shell_quote(file.string()) + " >" + shell_quote(report.string()) +
                              " 2>" + shell_quote(summary.string());
  const int status = std::system(command.c_str());
  if (status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    // The summary line in the test log: evidence the validator ran, and its counts.
    std::fputs(("glTF validator: " + semanticmesh::testing::read_text(summary)).c_str(), stdout);
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure()
         << "glTF validator on " << file.string() << " (status " << status
         << "): " << semanticmesh::testing::read_text(summary) << "\n"
         << semanticmesh::testing::read_text(report);
}

}  // namespace semanticmesh::io
