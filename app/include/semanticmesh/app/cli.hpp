#pragma once
// The command-line program: `semanticmesh <command> ...`.
// Exit codes: 0 success, 1 input errors (a file could not be used), 2 usage errors.

namespace semanticmesh::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitInputError = 1;
inline constexpr int kExitUsageError = 2;

int run_cli(int argc, char** argv);

}  // namespace semanticmesh::app
