#include "split_rim.hpp"

#include <algorithm>
#include <cmath>

#include "semanticmesh/core/vec_math.hpp"

namespace semanticmesh::fusion::detail {
namespace {

// Rim edge (a, b) of the component -> the new vertices embedded on it, in the rim's order.
using InsertedPoints = std::map<std::pair<int32_t, int32_t>, std::vector<int32_t>>;

// The point at rim parameter `place` on the closed polyline `loop` (vertex k at place k).
Vec3 point_along(const std::vector<Vec3>& loop, double place) {
  const size_t n = loop.size();
  const auto k = static_cast<size_t>(std::floor(place));
  const double t = place - static_cast<double>(k);
  const Vec3 &a = loop[k % n], &b = loop[(k + 1) % n];
  return Vec3{a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])};
}

// Each embedded rim point is either a vertex of ∂q (which may have slid along its side,
// and then takes its rest position there too, so a flat wall keeps the component rigid)
// or a new point between two of them, added to out.posed and recorded in `inserted`.
// No problem, or why the points cannot be placed.
Problem place_rim_points(const std::vector<int32_t>& rim, const Embedding& emb,
                         SplitComponent& out, InsertedPoints& inserted) {
  MeshSoup& comp = out.posed;
  const size_t n_rim = rim.size();
  out.rim_ids.assign(emb.rim.size(), kNone);
  std::vector<int32_t> vertex_of_entry(emb.rim.size(), kNone);
  for (size_t k = 0; k < n_rim; ++k) {
    if (k >= emb.rim_vertex_entry.size() || emb.rim_vertex_entry[k] == kNone)
      return {Failure::RimVertexLost, "a rim vertex was lost in the embedding"};
    vertex_of_entry[emb.rim_vertex_entry[k]] = static_cast<int32_t>(k);
  }
  std::vector<Vec3> posed_rim;
  for (int32_t v : rim)
    posed_rim.push_back(comp.positions[v]);
  size_t last_k = 0;
  for (size_t i = 0; i < emb.rim.size(); ++i) {
    if (vertex_of_entry[i] != kNone) {
      last_k = static_cast<size_t>(vertex_of_entry[i]);
      out.rim_ids[i] = rim[last_k];
      comp.positions[rim[last_k]] = point_along(posed_rim, emb.rim_vertex_place[last_k]);
      if (emb.rim_vertex_place[last_k] != static_cast<double>(last_k))
        out.rim_place[out.rim_ids[i]] = emb.rim_vertex_place[last_k];
      continue;
    }
    comp.positions.push_back(point_along(posed_rim, emb.rim_param[i]));
    out.rim_ids[i] = static_cast<int32_t>(comp.positions.size() - 1);
    inserted[{rim[last_k], rim[(last_k + 1) % n_rim]}].push_back(out.rim_ids[i]);
    out.rim_place[out.rim_ids[i]] = emb.rim_param[i];
  }
  return {};
}

// The outline of face t in its own order, with the points inserted on its rim edges
// (the rim runs against its faces: the face's edge a -> b is the rim's b -> a), and
// which of its edges were split.
std::vector<int32_t> outline_of(const Tri& t, const InsertedPoints& inserted,
                                std::array<bool, 3>& split) {
  std::vector<int32_t> outline;
  for (int i = 0; i < 3; ++i) {
    const int32_t a = t[i], b = t[(i + 1) % 3];
    outline.push_back(a);
    const auto found = inserted.find({b, a});
    split[i] = found != inserted.end();
    if (split[i]) outline.insert(outline.end(), found->second.rbegin(), found->second.rend());
  }
  return outline;
}

// Which face each directed edge belongs to, and the faces zipped together: `partner[f]`
// is the unsplit neighbour of a face f with one split edge, `taken[g]` whether g is one.
struct BandPairs {
  std::map<std::pair<int32_t, int32_t>, int32_t> face_of_edge;
  std::vector<int32_t> partner;
  std::vector<bool> taken;
};

// A face with one split edge a -> b is re-triangulated together with a neighbour across
// one of its other edges when that one is not split (the two halves of a band's quad):
// the points on a -> b are zipped to the two far corners, half to each, instead of all
// fanned from the one corner opposite a -> b (whose slivers, on a rim that follows a
// noisy wall, cut the strip below them). No partners unless `zip_bands`.
BandPairs pair_band_halves(const std::vector<Tri>& faces, const InsertedPoints& inserted,
                           bool zip_bands) {
  const size_t n_faces = faces.size();
  BandPairs pairs;
  std::vector<int> splits_of(n_faces, 0);
  for (size_t f = 0; f < n_faces; ++f) {
    const Tri& t = faces[f];
    for (int i = 0; i < 3; ++i) {
      pairs.face_of_edge[{t[i], t[(i + 1) % 3]}] = static_cast<int32_t>(f);
      splits_of[f] += inserted.count({t[(i + 1) % 3], t[i]}) ? 1 : 0;
    }
  }
  pairs.partner.assign(n_faces, kNone);
  pairs.taken.assign(n_faces, false);
  for (size_t f = 0; f < n_faces && zip_bands; ++f) {
    if (splits_of[f] != 1) continue;
    const Tri& t = faces[f];
    int i = 0;
    while (!inserted.count({t[(i + 1) % 3], t[i]}))
      ++i;
    const int32_t a = t[i], b = t[(i + 1) % 3], c = t[(i + 2) % 3];
    for (const auto& across : {std::pair{a, c}, std::pair{c, b}}) {
      const auto it = pairs.face_of_edge.find(across);
      if (it == pairs.face_of_edge.end()) continue;
      const int32_t g = it->second;
      if (splits_of[g] != 0 || pairs.taken[g]) continue;
      pairs.partner[f] = g;
      pairs.taken[g] = true;
      break;
    }
  }
  return pairs;
}

// Face `source` (t, split on one edge a -> b, `outline` from outline_of) and its partner
// g re-triangulated as one quad: the points on a -> b zipped to the two far corners.
void zip_band_halves(const Tri& t, int32_t source, const std::vector<int32_t>& outline,
                     const std::array<bool, 3>& split, const BandPairs& pairs,
                     SplitComponent& out) {
  const MeshSoup& comp = out.posed;
  const int i = split[0] ? 0 : split[1] ? 1 : 2;
  const int32_t a = t[i], b = t[(i + 1) % 3], c = t[(i + 2) % 3];
  const int32_t g = pairs.partner[source];
  const Tri& u = comp.triangles[g];
  int32_t d = kNone;
  for (int32_t v : u) {
    if (v != a && v != b && v != c) d = v;
  }
  // The far corners: t0 next to a, t1 next to b; each point goes to the nearer half.
  const bool across_ca = pairs.face_of_edge.count({a, c}) && pairs.face_of_edge.at({a, c}) == g;
  const int32_t t0 = across_ca ? d : c, t1 = across_ca ? c : d;
  const int32_t s0 = across_ca ? g : source, s1 = across_ca ? source : g;
  // The bottom: a, the points on a -> b, b (outline from a).
  const auto at =
      static_cast<size_t>(std::find(outline.begin(), outline.end(), a) - outline.begin());
  std::vector<int32_t> bottom;
  for (size_t j = at;; j = (j + 1) % outline.size()) {
    bottom.push_back(outline[j]);
    if (outline[j] == b) break;
  }
  std::vector<double> length_to{0};
  for (size_t k = 1; k < bottom.size(); ++k)
    length_to.push_back(length_to.back() +
                        norm(sub(comp.positions[bottom[k]], comp.positions[bottom[k - 1]])));
  size_t half = 0;  // the last point of t0's half
  while (half + 1 < bottom.size() && length_to[half + 1] <= 0.5 * length_to.back())
    ++half;
  for (size_t k = 0; k + 1 < bottom.size(); ++k) {
    const bool first = k < half;
    out.faces.push_back({bottom[k], bottom[k + 1], first ? t0 : t1});
    out.face_source.push_back(first ? s0 : s1);
  }
  out.faces.push_back({bottom[half], t1, t0});
  out.face_source.push_back(g);
}

// Otherwise a face with one split edge is fanned from its opposite corner; a face with
// two or three (a coarse door, a panel whose rim is its four corners) is fanned from a
// new vertex at its centroid, which the deformation then moves like any interior vertex.
void fan_split_face(const Tri& t, int32_t source, const std::vector<int32_t>& outline,
                    const std::array<bool, 3>& split, SplitComponent& out) {
  MeshSoup& comp = out.posed;
  const int splits = split[0] + split[1] + split[2];
  int32_t hub;
  size_t from = 0;  // the outline position the fan starts at
  if (splits == 1) {
    const int i = split[0] ? 0 : split[1] ? 1 : 2;
    hub = t[(i + 2) % 3];  // the corner opposite the split edge
    from = static_cast<size_t>(std::find(outline.begin(), outline.end(), hub) - outline.begin());
  } else {
    Vec3 centroid{0, 0, 0};
    for (int32_t v : t)
      centroid = add(centroid, scale(comp.positions[v], 1.0 / 3));
    comp.positions.push_back(centroid);
    hub = static_cast<int32_t>(comp.positions.size() - 1);
  }
  const size_t m = outline.size();
  for (size_t j = 0; j < m; ++j) {
    const int32_t p = outline[(from + j) % m], q = outline[(from + j + 1) % m];
    if (p == hub || q == hub) continue;
    out.faces.push_back({p, q, hub});
    out.face_source.push_back(source);
  }
}

}  // namespace

Problem split_component_rim(const MeshSoup& posed, const std::vector<int32_t>& rim,
                            const Embedding& emb, SplitComponent& out, bool zip_bands) {
  out = {};
  out.posed = posed;
  InsertedPoints inserted;
  if (Problem problem = place_rim_points(rim, emb, out, inserted)) return problem;
  // Split the component faces on the rim edges that received new vertices.
  const BandPairs pairs = pair_band_halves(out.posed.triangles, inserted, zip_bands);
  const size_t n_faces = out.posed.triangles.size();
  for (size_t f = 0; f < n_faces; ++f) {
    const Tri& t = out.posed.triangles[f];
    const auto source = static_cast<int32_t>(f);
    if (pairs.taken[f]) continue;  // re-triangulated with the split face it borders
    std::array<bool, 3> split{};
    const std::vector<int32_t> outline = outline_of(t, inserted, split);
    if (!split[0] && !split[1] && !split[2]) {
      out.faces.push_back(t);
      out.face_source.push_back(source);
    } else if (pairs.partner[f] != kNone) {
      zip_band_halves(t, source, outline, split, pairs, out);
    } else {
      fan_split_face(t, source, outline, split, out);
    }
  }
  return {};
}

}  // namespace semanticmesh::fusion::detail
