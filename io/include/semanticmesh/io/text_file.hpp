#pragma once
// Whole text files for the callers outside io (reports, journals read back): all-or-
// nothing writes, reads that say why they failed.
// Thread safety: free functions; safe to call concurrently on different paths.

#include <filesystem>
#include <string>
#include <string_view>

#include "semanticmesh/core/diagnostics.hpp"

namespace semanticmesh::io {

// Written to "<path>.part" and renamed over `path` once all of it is on disk, so a crash
// leaves either the old file or the new one, never half of one.
Diagnostics write_text_file(const std::filesystem::path& path, std::string_view text);

Result<std::string> read_text_file(const std::filesystem::path& path);

}  // namespace semanticmesh::io
