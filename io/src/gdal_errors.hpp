#pragma once
// GDAL's error callback turned into diagnostics (internal to io).

#include <cpl_error.h>

#include <string>
#include <vector>

namespace semanticmesh::io::detail {

// GDAL reports problems through a callback that prints to stderr by default. While one
// of these lives (per thread, as GDAL's handler stack is; the innermost one gets them),
// failures are collected to go into our diagnostics instead. Warnings are kept apart:
// most (e.g. about a ".part" extension) are dropped because every condition we care
// about is checked here, but GEOS says why a geometry is invalid through one.
class GdalErrors {
 public:
  GdalErrors() {
    CPLPushErrorHandlerEx(&GdalErrors::collect, this);
    CPLErrorReset();
  }
  ~GdalErrors() { CPLPopErrorHandler(); }
  GdalErrors(const GdalErrors&) = delete;
  GdalErrors& operator=(const GdalErrors&) = delete;

  bool any() const { return !messages_.empty(); }
  // GDAL's last failure, or `fallback` when it said nothing.
  std::string last(std::string fallback) const {
    return messages_.empty() ? fallback : messages_.back();
  }
  // GDAL's last warning, or `fallback` when it gave none.
  std::string last_warning(std::string fallback) const {
    return warnings_.empty() ? fallback : warnings_.back();
  }

 private:
  static void CPL_STDCALL collect(CPLErr severity, CPLErrorNum, const char* message) {
    auto* self = static_cast<GdalErrors*>(CPLGetErrorHandlerUserData());
    if (severity >= CE_Failure) self->messages_.emplace_back(message ? message : "");
    if (severity == CE_Warning) self->warnings_.emplace_back(message ? message : "");
  }
  std::vector<std::string> messages_;
  std::vector<std::string> warnings_;
};

}  // namespace semanticmesh::io::detail
