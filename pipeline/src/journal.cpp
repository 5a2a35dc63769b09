#include "journal.hpp"

#include <fstream>

namespace semanticmesh::pipeline {

Result<Journal> Journal::open(const std::filesystem::path& path, bool keep) {
  std::FILE* f = std::fopen(path.c_str(), keep ? "ab" : "wb");
  if (!f) return make_error<Journal>(path.string(), 0, "cannot open the run journal for writing");
  return make_result(Journal(f), {});
}

Journal::Journal(Journal&& other) noexcept : file_(other.file_) {
  other.file_ = nullptr;
}

Journal::~Journal() {
  if (file_) std::fclose(file_);
}

bool Journal::append(const nlohmann::ordered_json& entry) {
  const std::string line =
      entry.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  return std::fwrite(line.data(), 1, line.size(), file_) == line.size() && std::fflush(file_) == 0;
}

std::vector<nlohmann::json> Journal::read(const std::filesystem::path& path) {
  std::vector<nlohmann::json> out;
  std::ifstream in(path, std::ios::binary);
  std::string line;
  while (std::getline(in, line)) {
    if (in.eof()) break;  // no newline after it: the crash cut this line short
    nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object()) break;  // nothing after a bad line is trusted
    out.push_back(std::move(j));
  }
  return out;
}

}  // namespace semanticmesh::pipeline
