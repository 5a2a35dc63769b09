#include "journal.hpp"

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

void Journal::for_each(const std::filesystem::path& path,
                       const std::function<void(const nlohmann::json&, uint64_t)>& visit) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  uint64_t offset = 0;
  while (std::getline(in, line)) {
    if (in.eof()) break;  // no newline after it: the crash cut this line short
    nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object()) break;  // nothing after a bad line is trusted
    visit(j, offset);
    offset += line.size() + 1;
  }
}

nlohmann::json Journal::read_at(std::ifstream& in, uint64_t offset) {
  in.clear();
  in.seekg(static_cast<std::streamoff>(offset));
  std::string line;
  if (!std::getline(in, line)) return nullptr;
  nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
  return j.is_discarded() ? nlohmann::json() : j;
}

}  // namespace semanticmesh::pipeline
