#include "semanticmesh/tiling/split.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "seam_weld.hpp"
#include "semanticmesh/core/soup_edit.hpp"
#include "semanticmesh/core/vec_math.hpp"
#include "semanticmesh/tiling/footprint_index.hpp"

namespace semanticmesh::tiling {
namespace {

// Area-weighted centroid of the footprint's polygons (holes subtracted).
Point2 centroid(const Footprint& f) {
  double a = 0, cx = 0, cy = 0;
  auto add = [&](const Ring& r) {
    for (size_t i = 0, j = r.size() - 1; i < r.size(); j = i++) {
      const double w = r[j][0] * r[i][1] - r[i][0] * r[j][1];
      a += w;
      cx += (r[j][0] + r[i][0]) * w;
      cy += (r[j][1] + r[i][1]) * w;
    }
  };
  for (const FootprintPolygon& p : f.polygons) {
    add(p.outer);
    for (const Ring& h : p.holes)
      add(h);
  }
  if (std::abs(a) < 1e-12) return f.polygons.empty() ? Point2{0, 0} : f.polygons[0].outer[0];
  return {cx / (3 * a), cy / (3 * a)};
}

int32_t find(std::vector<int32_t>& parent, int32_t v) {
  while (parent[v] != v) {
    parent[v] = parent[parent[v]];
    v = parent[v];
  }
  return v;
}

// Connected pieces of a soup, joined through shared positions: piece id per face.
std::vector<int32_t> pieces_of(const MeshSoup& soup, size_t& count) {
  std::vector<int32_t> parent(soup.positions.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (const Tri& t : soup.triangles) {
    const int32_t a = find(parent, t[0]);
    for (int k = 1; k < 3; ++k) {
      const int32_t b = find(parent, t[k]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  std::vector<int32_t> id(soup.positions.size(), kNone), piece(soup.triangles.size());
  count = 0;
  for (size_t f = 0; f < soup.triangles.size(); ++f) {
    const int32_t root = find(parent, soup.triangles[f][0]);
    if (id[root] == kNone) id[root] = static_cast<int32_t>(count++);
    piece[f] = id[root];
  }
  return piece;
}

}  // namespace

struct Splitter::Impl {
  LocalFrame frame;
  std::vector<Footprint> footprints;
  std::vector<TileExtent> tiles;
  SplitOptions options;
  FootprintIndex index;
  std::vector<std::vector<int32_t>> tiles_of;  // per footprint: tiles under it
  std::vector<size_t> tiles_missing;           // per footprint: how many not added yet
  std::vector<std::vector<std::pair<size_t, MeshSoup>>> pieces;  // per footprint: (tile, faces)
  std::vector<std::vector<int32_t>> footprints_of_tile;
  std::vector<char> added, released, incomplete;
  std::vector<double> footprint_area;
  size_t waiting = 0, max_waiting = 0;

  Impl(const LocalFrame& f, std::vector<Footprint> given, std::vector<TileExtent> t,
       const SplitOptions& o)
      : frame(f), footprints(std::move(given)), tiles(std::move(t)), options(o), index(footprints) {
    tiles_of.resize(footprints.size());
    pieces.resize(footprints.size());
    added.assign(tiles.size(), 0);
    released.assign(footprints.size(), 0);
    incomplete.assign(footprints.size(), 0);
    for (const Footprint& fp : footprints) {
      double area = 0;
      for (const FootprintPolygon& poly : fp.polygons) {
        area += std::abs(signed_area(poly.outer));
        for (const Ring& h : poly.holes)
          area -= std::abs(signed_area(h));
      }
      footprint_area.push_back(area);
    }
    footprints_of_tile.resize(tiles.size());
    for (size_t k = 0; k < tiles.size(); ++k) {
      footprints_of_tile[k] = index.overlapping(tiles[k].lo, tiles[k].hi, options.tolerance);
      for (int32_t b : footprints_of_tile[k])
        tiles_of[b].push_back(static_cast<int32_t>(k));
    }
    tiles_missing.resize(footprints.size());
    for (size_t b = 0; b < footprints.size(); ++b)
      tiles_missing[b] = tiles_of[b].size();
  }

  SplitBuilding assemble(size_t b, bool complete) {
    SplitBuilding out;
    out.id = footprints[b].id;
    out.complete = complete;
    std::vector<int32_t> piece_of_position;
    for (const auto& [tile, soup] : pieces[b]) {
      append_soup(out.mesh, soup);
      piece_of_position.resize(out.mesh.positions.size(), static_cast<int32_t>(tile));
      out.tiles.push_back(tiles[tile].name);
    }
    pieces[b].clear();
    pieces[b].shrink_to_fit();
    released[b] = 1;
    const detail::WeldResult weld =
        detail::weld_seams(out.mesh, piece_of_position, options.weld_tolerance);
    out.seam_vertices_welded = weld.vertices_merged;
    out.faces_collapsed = weld.faces_collapsed;
    // The building's own frame, at its footprint's centroid rounded to the metre.
    const Point2 c = centroid(footprints[b]);
    const Vec3 shift{std::round(c[0]), std::round(c[1]), 0.0};
    for (Vec3& p : out.mesh.positions)
      p = {p[0] - shift[0], p[1] - shift[1], p[2] - shift[2]};
    out.mesh.frame = LocalFrame{
        frame.crs, {frame.origin[0] + shift[0], frame.origin[1] + shift[1], frame.origin[2]}};
    out.faces = out.mesh.face_count();
    for (size_t f = 0; f < out.faces; ++f)
      out.area += triangle_area(out.mesh, f);
    return out;
  }
};

Splitter::Splitter(const LocalFrame& frame, std::vector<Footprint> footprints,
                   std::vector<TileExtent> tiles, const SplitOptions& options)
    : impl_(std::make_unique<Impl>(frame, std::move(footprints), std::move(tiles), options)) {}
Splitter::Splitter(Splitter&&) noexcept = default;
Splitter& Splitter::operator=(Splitter&&) noexcept = default;
Splitter::~Splitter() = default;

std::vector<size_t> Splitter::visit_order() const {
  const auto& tiles = impl_->tiles;
  std::vector<size_t> order(tiles.size());
  std::iota(order.begin(), order.end(), 0);
  if (tiles.empty()) return order;
  // Sweep rows across the shorter side, so the buildings waiting are those on one row's
  // edge; alternate the direction of travel so consecutive tiles stay neighbours.
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  std::vector<Point2> centre(tiles.size());
  std::vector<double> sizes;
  for (size_t k = 0; k < tiles.size(); ++k) {
    centre[k] = {(tiles[k].lo[0] + tiles[k].hi[0]) / 2, (tiles[k].lo[1] + tiles[k].hi[1]) / 2};
    x0 = std::min(x0, centre[k][0]), x1 = std::max(x1, centre[k][0]);
    y0 = std::min(y0, centre[k][1]), y1 = std::max(y1, centre[k][1]);
  }
  const int across = x1 - x0 <= y1 - y0 ? 0 : 1;  // rows run along this axis
  const int along = 1 - across;
  for (const TileExtent& t : tiles)
    sizes.push_back(t.hi[along] - t.lo[along]);
  std::nth_element(sizes.begin(), sizes.begin() + sizes.size() / 2, sizes.end());
  const double row_height = std::max(sizes[sizes.size() / 2], 1e-9);
  const double start = along == 1 ? y0 : x0;
  std::vector<int64_t> row(tiles.size());
  for (size_t k = 0; k < tiles.size(); ++k)
    row[k] = std::llround((centre[k][along] - start) / row_height);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    if (row[a] != row[b]) return row[a] < row[b];
    const bool forward = row[a] % 2 == 0;
    if (centre[a][across] != centre[b][across])
      return forward == (centre[a][across] < centre[b][across]);
    return tiles[a].name < tiles[b].name;
  });
  return order;
}

TileOutput Splitter::add_tile(size_t tile, const MeshSoup& mesh) {
  Impl& s = *impl_;
  TileOutput out;
  TileAccount& acc = out.account;
  acc.name = s.tiles[tile].name;
  acc.faces_in = mesh.face_count();
  s.added[tile] = 1;

  // The footprint each face's centroid lies in, and each face's area.
  std::vector<int32_t> owner(mesh.face_count());
  std::vector<double> area(mesh.face_count());
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    const Tri& t = mesh.triangles[f];
    const Vec3 &a = mesh.positions[t[0]], &b = mesh.positions[t[1]], &c = mesh.positions[t[2]];
    owner[f] =
        s.index.owner({(a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3}, s.options.tolerance);
    area[f] = triangle_area(mesh, f);
    acc.area_in += area[f];
  }
  // Whole pieces where one side clearly holds them.
  const std::vector<int32_t> piece = pieces_of(mesh, acc.pieces);
  std::vector<std::map<int32_t, double>> share(acc.pieces);  // footprint (kNone: outside) -> area
  std::vector<double> piece_area(acc.pieces, 0.0);
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    share[piece[f]][owner[f]] += area[f];
    piece_area[piece[f]] += area[f];
  }
  constexpr int32_t kFaceByFace = kNone - 1;
  std::vector<int32_t> whole(acc.pieces, kFaceByFace);  // footprint, kNone or kFaceByFace
  for (size_t p = 0; p < acc.pieces; ++p) {
    for (const auto& [b, a] : share[p]) {
      if (a >= s.options.piece_share * piece_area[p]) whole[p] = b;
    }
    acc.pieces_split += whole[p] == kFaceByFace;
  }
  // In split pieces, the footprints each piece covers enough of (by plan area).
  std::vector<std::map<int32_t, double>> plan(acc.pieces);
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    if (whole[piece[f]] != kFaceByFace || owner[f] == kNone) continue;
    const Tri& t = mesh.triangles[f];
    const Vec3 &a = mesh.positions[t[0]], &b = mesh.positions[t[1]], &c = mesh.positions[t[2]];
    plan[piece[f]][owner[f]] += 0.5 * std::abs(orient2d({a[0], a[1]}, {b[0], b[1]}, {c[0], c[1]}));
  }
  auto covers = [&](int32_t p, int32_t b) {
    return plan[p][b] >= s.options.skin_cover * s.footprint_area[b];
  };
  std::map<int32_t, std::vector<char>> faces_of;  // footprint -> faces it takes
  std::vector<char> rest(mesh.face_count(), 0);
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    int32_t b = whole[piece[f]];
    if (b == kFaceByFace) b = owner[f] != kNone && covers(piece[f], owner[f]) ? owner[f] : kNone;
    if (b == kNone) {
      rest[f] = 1;
      ++acc.faces_to_remainder;
      acc.area_to_remainder += area[f];
      continue;
    }
    auto [it, fresh] = faces_of.try_emplace(b);
    if (fresh) it->second.assign(mesh.face_count(), 0);
    it->second[f] = 1;
    ++acc.faces_to_buildings;
    acc.area_to_buildings += area[f];
  }
  out.remainder = select_faces(mesh, rest);
  for (auto& [b, keep] : faces_of) {
    if (s.pieces[b].empty()) ++s.waiting;
    s.pieces[b].emplace_back(tile, select_faces(mesh, keep));
  }
  s.max_waiting = std::max(s.max_waiting, s.waiting);
  // Buildings whose last tile this was are complete.
  for (int32_t b : s.footprints_of_tile[tile]) {
    if (--s.tiles_missing[b] > 0 || s.pieces[b].empty()) continue;
    out.released.push_back(s.assemble(b, !s.incomplete[b]));
    --s.waiting;
  }
  return out;
}

std::vector<SplitBuilding> Splitter::skip_tile(size_t tile) {
  Impl& s = *impl_;
  std::vector<SplitBuilding> out;
  s.added[tile] = 1;
  for (int32_t b : s.footprints_of_tile[tile]) {
    s.incomplete[b] = 1;
    if (--s.tiles_missing[b] > 0 || s.pieces[b].empty()) continue;
    out.push_back(s.assemble(b, false));
    --s.waiting;
  }
  return out;
}

void Splitter::mark_incomplete(size_t tile) {
  for (int32_t b : impl_->footprints_of_tile[tile])
    impl_->incomplete[b] = 1;
}

const std::vector<int32_t>& Splitter::footprints_of_tile(size_t tile) const {
  return impl_->footprints_of_tile[tile];
}

std::vector<SplitBuilding> Splitter::finish() {
  std::vector<SplitBuilding> out;
  for (size_t b = 0; b < impl_->footprints.size(); ++b) {
    if (impl_->pieces[b].empty()) continue;
    out.push_back(impl_->assemble(b, false));
    --impl_->waiting;
  }
  return out;
}

size_t Splitter::waiting() const {
  return impl_->waiting;
}
size_t Splitter::max_waiting() const {
  return impl_->max_waiting;
}

std::vector<std::string> Splitter::empty_footprints() const {
  std::vector<std::string> out;
  for (size_t b = 0; b < impl_->footprints.size(); ++b) {
    if (impl_->tiles_missing[b] == 0 && !impl_->released[b]) out.push_back(impl_->footprints[b].id);
  }
  return out;
}

}  // namespace semanticmesh::tiling
