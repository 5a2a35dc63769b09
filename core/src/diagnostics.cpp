#include "semanticmesh/core/diagnostics.hpp"

#include <algorithm>

namespace semanticmesh {

std::string format(const Diagnostic& d) {
  std::string out;
  if (!d.file.empty()) {
    out += d.file;
    if (d.line > 0) {
      out += ':';
      out += std::to_string(d.line);
    }
    out += ": ";
  }
  out += d.severity == Severity::Error ? "error: " : "warning: ";
  out += d.message;
  return out;
}

void Diagnostics::error(std::string file, int64_t line, std::string message) {
  items_.push_back({Severity::Error, std::move(file), line, std::move(message)});
}

void Diagnostics::warning(std::string file, int64_t line, std::string message, Lost lost) {
  items_.push_back({Severity::Warning, std::move(file), line, std::move(message), lost});
}

void Diagnostics::append(const Diagnostics& other) {
  items_.insert(items_.end(), other.items_.begin(), other.items_.end());
}

bool Diagnostics::has_errors() const {
  return error_count() > 0;
}

size_t Diagnostics::error_count() const {
  return std::count_if(items_.begin(), items_.end(),
                       [](const Diagnostic& d) { return d.severity == Severity::Error; });
}

size_t Diagnostics::warning_count() const {
  return items_.size() - error_count();
}

Lost Diagnostics::worst_loss() const {
  Lost worst = Lost::Nothing;
  for (const Diagnostic& d : items_)
    worst = std::max(worst, d.lost);
  return worst;
}

}  // namespace semanticmesh
