#include "split_rim.hpp"

#include <algorithm>
#include <cmath>

#include "semanticmesh/core/vec_math.hpp"

namespace semanticmesh::fusion::detail {

Problem split_component_rim(const MeshSoup& posed, const std::vector<int32_t>& rim,
                            const Embedding& emb, SplitComponent& out, bool zip_bands) {
  out = {};
  out.posed = posed;
  MeshSoup& comp = out.posed;
  const size_t n_rim = rim.size();
  out.rim_ids.assign(emb.rim.size(), kNone);
  std::map<std::pair<int32_t, int32_t>, std::vector<int32_t>> inserted;  // rim edge -> new vertices
  // Each embedded rim point is either a vertex of ∂q (which may have slid along its side,
  // and then takes its rest position there too, so a flat wall keeps the component rigid)
  // or a new point between two of them.
  std::vector<int32_t> vertex_of_entry(emb.rim.size(), kNone);
  for (size_t k = 0; k < n_rim; ++k) {
    if (k >= emb.rim_vertex_entry.size() || emb.rim_vertex_entry[k] == kNone)
      return {Failure::RimVertexLost, "a rim vertex was lost in the embedding"};
    vertex_of_entry[emb.rim_vertex_entry[k]] = static_cast<int32_t>(k);
  }
  std::vector<Vec3> posed_rim;
  for (int32_t v : rim)
    posed_rim.push_back(comp.positions[v]);
  auto along = [&](double place) {
    const auto k = static_cast<size_t>(std::floor(place));
    const double t = place - static_cast<double>(k);
    const Vec3 &a = posed_rim[k % n_rim], &b = posed_rim[(k + 1) % n_rim];
    return Vec3{a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])};
  };
  size_t last_k = 0;
  for (size_t i = 0; i < emb.rim.size(); ++i) {
    if (vertex_of_entry[i] != kNone) {
      last_k = static_cast<size_t>(vertex_of_entry[i]);
      out.rim_ids[i] = rim[last_k];
      comp.positions[rim[last_k]] = along(emb.rim_vertex_place[last_k]);
      if (emb.rim_vertex_place[last_k] != static_cast<double>(last_k))
        out.rim_place[out.rim_ids[i]] = emb.rim_vertex_place[last_k];
      continue;
    }
    comp.positions.push_back(along(emb.rim_param[i]));
    out.rim_ids[i] = static_cast<int32_t>(comp.positions.size() - 1);
    inserted[{rim[last_k], rim[(last_k + 1) % n_rim]}].push_back(out.rim_ids[i]);
    out.rim_place[out.rim_ids[i]] = emb.rim_param[i];
  }
  // Split the component faces on the rim edges that received new vertices.
  // The outline of face f in its own order, with the points inserted on its rim edges
  // (the rim runs against its faces: the face's edge a -> b is the rim's b -> a), and
  // which of its edges were split.
  const auto outline_of = [&](const Tri& t, std::array<bool, 3>& split) {
    std::vector<int32_t> outline;
    for (int i = 0; i < 3; ++i) {
      const int32_t a = t[i], b = t[(i + 1) % 3];
      outline.push_back(a);
      const auto found = inserted.find({b, a});
      split[i] = found != inserted.end();
      if (split[i]) outline.insert(outline.end(), found->second.rbegin(), found->second.rend());
    }
    return outline;
  };
  // A face with one split edge a -> b is re-triangulated together with a neighbour across
  // one of its other edges when that one is not split (the two halves of a band's quad):
  // the points on a -> b are zipped to the two far corners, half to each, instead of all
  // fanned from the one corner opposite a -> b (whose slivers, on a rim that follows a
  // noisy wall, cut the strip below them).
  const size_t n_faces = comp.triangles.size();
  std::map<std::pair<int32_t, int32_t>, int32_t> face_of_edge;
  std::vector<int> splits_of(n_faces, 0);
  for (size_t f = 0; f < n_faces; ++f) {
    const Tri& t = comp.triangles[f];
    for (int i = 0; i < 3; ++i) {
      face_of_edge[{t[i], t[(i + 1) % 3]}] = static_cast<int32_t>(f);
      splits_of[f] += inserted.count({t[(i + 1) % 3], t[i]}) ? 1 : 0;
    }
  }
  std::vector<int32_t> partner(n_faces, kNone);
  std::vector<bool> taken(n_faces, false);
  for (size_t f = 0; f < n_faces && zip_bands; ++f) {
    if (splits_of[f] != 1) continue;
    const Tri& t = comp.triangles[f];
    int i = 0;
    while (!inserted.count({t[(i + 1) % 3], t[i]}))
      ++i;
    const int32_t a = t[i], b = t[(i + 1) % 3], c = t[(i + 2) % 3];
    for (const auto& across : {std::pair{a, c}, std::pair{c, b}}) {
      const auto it = face_of_edge.find(across);
      if (it == face_of_edge.end()) continue;
      const int32_t g = it->second;
      if (splits_of[g] != 0 || taken[g]) continue;
      partner[f] = g;
      taken[g] = true;
      break;
    }
  }
  for (size_t f = 0; f < n_faces; ++f) {
    const Tri& t = comp.triangles[f];
    const auto source = static_cast<int32_t>(f);
    if (taken[f]) continue;  // re-triangulated with the split face it borders
    std::array<bool, 3> split{};
    const std::vector<int32_t> outline = outline_of(t, split);
    const int splits = split[0] + split[1] + split[2];
    if (splits == 0) {
      out.faces.push_back(t);
      out.face_source.push_back(source);
      continue;
    }
    if (partner[f] != kNone) {
      const int i = split[0] ? 0 : split[1] ? 1 : 2;
      const int32_t a = t[i], b = t[(i + 1) % 3], c = t[(i + 2) % 3];
      const int32_t g = partner[f];
      const Tri& u = comp.triangles[g];
      int32_t d = kNone;
      for (int32_t v : u) {
        if (v != a && v != b && v != c) d = v;
      }
      // The far corners: t0 next to a, t1 next to b; each point goes to the nearer half.
      const bool across_ca = face_of_edge.count({a, c}) && face_of_edge.at({a, c}) == g;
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
      continue;
    }
    // Otherwise a face with one such edge is fanned from its opposite corner; a face with
    // two or three (a coarse door, a panel whose rim is its four corners) is fanned from a
    // new vertex at its centroid, which the deformation then moves like any interior vertex.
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
  return {};
}

}  // namespace semanticmesh::fusion::detail
