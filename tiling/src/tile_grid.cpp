#include "semanticmesh/tiling/tile_grid.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

namespace semanticmesh::tiling {
namespace {

// Centre = offset + pitch * cell along one axis, and the largest half size seen.
struct AxisFit {
  double offset = 0, pitch = 0, half = 0;
};

AxisFit fit_axis(const std::vector<std::pair<int, std::pair<double, double>>>& samples) {
  // samples: (cell, (lo, hi)) of the known tiles with a cell.
  AxisFit fit;
  double n = 0, si = 0, sc = 0, sii = 0, sic = 0, width = 0;
  for (const auto& [cell, span] : samples) {
    const double c = (span.first + span.second) / 2;
    n += 1;
    si += cell;
    sc += c;
    sii += static_cast<double>(cell) * cell;
    sic += cell * c;
    width = std::max(width, span.second - span.first);
  }
  const double det = n * sii - si * si;
  if (det > 0.5) {  // at least two distinct cells
    fit.pitch = (n * sic - si * sc) / det;
    fit.offset = (sc - fit.pitch * si) / n;
  } else {
    fit.pitch = width;
    fit.offset = sc / n - fit.pitch * si / n;
  }
  fit.half = std::max(width, std::abs(fit.pitch)) / 2;
  return fit;
}

}  // namespace

std::optional<std::array<int, 2>> tile_cell(std::string_view name) {
  constexpr std::string_view prefix = "Tile_";
  if (!name.starts_with(prefix)) return std::nullopt;
  std::array<int, 2> cell{};
  const char* p = name.data() + prefix.size();
  const char* end = name.data() + name.size();
  for (int axis = 0; axis < 2; ++axis) {
    if (axis == 1) {
      if (p == end || *p != '_') return std::nullopt;
      ++p;
    }
    if (p != end && *p == '+') ++p;  // from_chars takes '-' but not '+'
    const auto [next, ec] = std::from_chars(p, end, cell[axis]);
    if (ec != std::errc() || next == p) return std::nullopt;
    p = next;
  }
  if (p != end && *p != '_') return std::nullopt;
  return cell;
}

std::vector<TileExtent> estimate_unknown_extents(std::vector<TileExtent> extents,
                                                 const std::vector<char>& known) {
  std::vector<std::pair<int, std::pair<double, double>>> xs, ys;
  Point2 all_lo{0, 0}, all_hi{0, 0};
  bool any = false;
  for (size_t k = 0; k < extents.size(); ++k) {
    if (!known[k]) continue;
    const TileExtent& e = extents[k];
    all_lo = any ? Point2{std::min(all_lo[0], e.lo[0]), std::min(all_lo[1], e.lo[1])} : e.lo;
    all_hi = any ? Point2{std::max(all_hi[0], e.hi[0]), std::max(all_hi[1], e.hi[1])} : e.hi;
    any = true;
    if (const auto cell = tile_cell(e.name)) {
      xs.push_back({(*cell)[0], {e.lo[0], e.hi[0]}});
      ys.push_back({(*cell)[1], {e.lo[1], e.hi[1]}});
    }
  }
  if (!any) {  // nothing to place it by
    const double big = std::numeric_limits<double>::max() / 4;
    all_lo = {-big, -big};
    all_hi = {big, big};
  }
  const bool grid = !xs.empty();  // xs and ys hold the same tiles
  const AxisFit fx = grid ? fit_axis(xs) : AxisFit{}, fy = grid ? fit_axis(ys) : AxisFit{};
  for (size_t k = 0; k < extents.size(); ++k) {
    if (known[k]) continue;
    TileExtent& e = extents[k];
    const auto cell = tile_cell(e.name);
    if (!cell || !grid) {
      e.lo = all_lo;
      e.hi = all_hi;
      continue;
    }
    const double cx = fx.offset + fx.pitch * (*cell)[0];
    const double cy = fy.offset + fy.pitch * (*cell)[1];
    e.lo = {cx - fx.half, cy - fy.half};
    e.hi = {cx + fx.half, cy + fy.half};
  }
  return extents;
}

}  // namespace semanticmesh::tiling
