#pragma once
// GDAL reports errors to stderr by default; libraries do not print. While one of these
// lives, this thread's GDAL errors are dropped (the caller says what failed).

#include <cpl_error.h>

namespace semanticmesh::tiling::detail {

struct QuietGdal {
  QuietGdal() { CPLPushErrorHandler(CPLQuietErrorHandler); }
  ~QuietGdal() { CPLPopErrorHandler(); }
  QuietGdal(const QuietGdal&) = delete;
  QuietGdal& operator=(const QuietGdal&) = delete;
};

}  // namespace semanticmesh::tiling::detail
