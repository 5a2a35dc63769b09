#pragma once
// Each subcommand registers itself on the application and sets `exit_code` when it runs
// (internal to app).

#include <CLI/CLI.hpp>

#include "semanticmesh/core/diagnostics.hpp"

namespace semanticmesh::app {

void add_info_command(CLI::App& app, int& exit_code);
void add_convert_command(CLI::App& app, int& exit_code);
void add_synth_command(CLI::App& app, int& exit_code);
void add_fuse_command(CLI::App& app, int& exit_code);
void add_split_command(CLI::App& app, int& exit_code);
void add_run_command(CLI::App& app, int& exit_code);
void add_merge_command(CLI::App& app, int& exit_code);
void add_compare_command(CLI::App& app, int& exit_code);
void add_view_command(CLI::App& app, int& exit_code);

// Writes diagnostics to stderr, one per line, "file:line: error: message".
void print_diagnostics(const Diagnostics& diagnostics);

}  // namespace semanticmesh::app
