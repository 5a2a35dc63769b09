#include "embed.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace semanticmesh::fusion::detail {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
struct VInfo {
  int32_t id = kNone;    // patch-local vertex, or kNone for a vertex the embedding made
  int32_t rim = kNone;   // index of the ∂q vertex it is, if any
  bool steiner = false;  // a free vertex added to shape the strip (step 7)
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<VInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
// Exact_predicates_tag: crossing constraints (rim edges over patch edges) are split at
// their intersection, which is how the "intersection points" of the method arise.
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;

constexpr double kEps = 1e-9;

double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

// Barycentric coordinates of p in triangle abc (2D).
std::array<double, 3> barycentric(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c) {
  const double area = cross(a, b, c);
  return {cross(p, b, c) / area, cross(a, p, c) / area, cross(a, b, p) / area};
}

bool segments_cross(const Vec2& p, const Vec2& q, const Vec2& a, const Vec2& b) {
  const double d1 = cross(a, b, p), d2 = cross(a, b, q), d3 = cross(p, q, a), d4 = cross(p, q, b);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

bool inside_polygon(const std::vector<Vec2>& poly, const Vec2& p) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2 &a = poly[i], &b = poly[j];
    if ((a[1] > p[1]) != (b[1] > p[1]) &&
        p[0] < (b[0] - a[0]) * (p[1] - a[1]) / (b[1] - a[1]) + a[0])
      in = !in;
  }
  return in;
}

// Position of p along the rim as k + t when it lies on edge k (within kEps), or -1.
double rim_parameter(const std::vector<Vec2>& rim, const Vec2& p) {
  for (size_t k = 0; k < rim.size(); ++k) {
    const Vec2& a = rim[k];
    const Vec2& b = rim[(k + 1) % rim.size()];
    const double dx = b[0] - a[0], dy = b[1] - a[1], len2 = dx * dx + dy * dy;
    if (len2 == 0) continue;
    const double t = ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2;
    if (t < -kEps || t > 1 + kEps) continue;
    const double ex = p[0] - a[0] - t * dx, ey = p[1] - a[1] - t * dy;
    if (ex * ex + ey * ey <= kEps * kEps * std::max(1.0, len2))
      return static_cast<double>(k) + std::clamp(t, 0.0, 1.0);
  }
  return -1;
}

}  // namespace

Embedding embed_rim(const PatchGeometry& patch, const std::vector<Vec2>& u,
                    const std::vector<std::array<Vec2, 3>>& face_uv,
                    const std::vector<Vec2>& rim_in) {
  Embedding e;
  const auto& tris = patch.triangles;
  // Step 7, the collapsing half, done before cutting so the slivers are never made: a rim
  // vertex a hair from a patch vertex moves onto it, and a patch vertex a hair from a rim
  // edge is threaded onto the rim. A hair is 0.2 of the rim's mean edge. The rim moves
  // by less than that; the original surface not at all.
  const size_t n = rim_in.size();
  double perimeter_in = 0;
  for (size_t k = 0; k < n; ++k) {
    const Vec2 &a = rim_in[k], &b = rim_in[(k + 1) % n];
    perimeter_in += std::hypot(b[0] - a[0], b[1] - a[1]);
  }
  const double hair = 0.2 * perimeter_in / static_cast<double>(std::max<size_t>(n, 1));
  std::vector<Vec2> moved = rim_in;
  std::vector<bool> on_rim_already(patch.positions.size(), false);
  for (size_t k = 0; k < n; ++k) {
    int32_t best = kNone;
    double best_d = hair;
    for (size_t v = 0; v < u.size(); ++v) {
      if (on_rim_already[v] || !std::isfinite(u[v][0])) continue;
      const double d = std::hypot(u[v][0] - rim_in[k][0], u[v][1] - rim_in[k][1]);
      if (d < best_d) {
        best_d = d;
        best = static_cast<int32_t>(v);
      }
    }
    if (best != kNone) {
      moved[k] = u[best];
      on_rim_already[best] = true;
    }
  }
  // A rim vertex between two collinear rim edges may slide along them: where a patch
  // edge crosses the rim a hair from it, it steps away, so no tiny rim edge is cut. The
  // rim's shape does not change; corners and vertex 0 stay. `place[k]` says where on the
  // original rim (k + t) vertex k went; the component's rest shape follows it.
  std::vector<double> place(n);
  for (size_t k = 0; k < n; ++k)
    place[k] = static_cast<double>(k);
  for (size_t k = 1; k < n; ++k) {
    const Vec2 &prev = moved[k - 1], &next = moved[(k + 1) % n];
    Vec2& q = moved[k];
    const double ax = next[0] - prev[0], ay = next[1] - prev[1], len = std::hypot(ax, ay);
    if (len == 0 || std::abs(ax * (q[1] - prev[1]) - ay * (q[0] - prev[0])) > 1e-9 * len * len)
      continue;
    bool snapped = false;
    for (size_t v = 0; v < u.size() && !snapped; ++v)
      snapped = u[v] == q;
    if (snapped) continue;
    const Vec2 dir{ax / len, ay / len};
    const double original_here = (q[0] - prev[0]) * dir[0] + (q[1] - prev[1]) * dir[1];
    double here = original_here;
    for (const Tri& t : tris) {
      for (int i = 0; i < 3; ++i) {
        const Vec2 &a = u[t[i]], &b = u[t[(i + 1) % 3]];
        if (!std::isfinite(a[0]) || !std::isfinite(b[0])) continue;
        const double ex = b[0] - a[0], ey = b[1] - a[1];
        const double den = ax * ey - ay * ex;
        if (std::abs(den) < 1e-12) continue;
        const double s_rim = ((a[0] - prev[0]) * ey - (a[1] - prev[1]) * ex) / den;
        const double s_edge = ((a[0] - prev[0]) * ay - (a[1] - prev[1]) * ax) / den;
        if (s_edge <= 0 || s_edge >= 1 || s_rim <= 0 || s_rim >= 1) continue;
        const double at = s_rim * len;
        if (std::abs(at - here) >= hair) continue;
        const double to = at + (here < at ? -hair : hair);
        if (to < 2 * hair || to > len - 2 * hair) continue;  // no room: leave it
        if (here == original_here) here = to;                // one step at most
      }
    }
    if (here == original_here) continue;
    q = {prev[0] + dir[0] * here, prev[1] + dir[1] * here};
    const double len_prev =
        std::hypot(rim_in[k][0] - rim_in[k - 1][0], rim_in[k][1] - rim_in[k - 1][1]);
    const double len_next =
        std::hypot(rim_in[(k + 1) % n][0] - rim_in[k][0], rim_in[(k + 1) % n][1] - rim_in[k][1]);
    const double shift = here - original_here;
    place[k] = shift > 0 ? static_cast<double>(k) + shift / len_next
                         : static_cast<double>(k) - 1 + (len_prev + shift) / len_prev;
  }
  std::vector<std::vector<std::pair<double, int32_t>>> inserts(n);
  for (size_t v = 0; v < u.size(); ++v) {
    if (on_rim_already[v] || !std::isfinite(u[v][0])) continue;
    for (size_t k = 0; k < n; ++k) {
      const Vec2 &a = moved[k], &b = moved[(k + 1) % n];
      const double dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy;
      if (l2 == 0) continue;
      const double t = ((u[v][0] - a[0]) * dx + (u[v][1] - a[1]) * dy) / l2;
      if (t < 0.15 || t > 0.85) continue;
      if (std::hypot(u[v][0] - a[0] - t * dx, u[v][1] - a[1] - t * dy) < hair) {
        inserts[k].push_back({t, static_cast<int32_t>(v)});
        on_rim_already[v] = true;
        break;
      }
    }
  }
  // The rim as cut: its points, and each point's place on the original rim (k + t).
  std::vector<Vec2> rim;
  std::vector<double> rim_place;
  for (size_t k = 0; k < n; ++k) {
    rim.push_back(moved[k]);
    rim_place.push_back(place[k]);
    std::sort(inserts[k].begin(), inserts[k].end());
    for (const auto& [t, v] : inserts[k]) {
      rim.push_back(u[v]);
      rim_place.push_back(static_cast<double>(k) + t);
    }
  }
  // A place on the cut rim (edge j at fraction t) as a place on the original rim.
  auto original_place = [&](double cut) {
    const auto j = static_cast<size_t>(std::floor(cut));
    const double t = cut - static_cast<double>(j);
    const double from = rim_place[j % rim.size()];
    const double to = j + 1 < rim.size() ? rim_place[j + 1] : static_cast<double>(n);
    return from + t * (to - from);
  };
  auto tri2d = [&](int32_t f) {
    return std::array<Vec2, 3>{u[tris[f][0]], u[tris[f][1]], u[tris[f][2]]};
  };

  // Which faces the rim touches: crossed by a rim edge, holding a rim vertex, or inside.
  std::vector<int32_t> touched;
  std::vector<bool> rim_vertex_placed(rim.size(), false);
  for (size_t f = 0; f < tris.size(); ++f) {
    const auto t = tri2d(static_cast<int32_t>(f));
    bool finite = true;
    for (const Vec2& p : t)
      finite = finite && std::isfinite(p[0]) && std::isfinite(p[1]);
    if (!finite) continue;
    bool hit = false;
    for (size_t k = 0; k < rim.size() && !hit; ++k) {
      const Vec2 &p = rim[k], &q = rim[(k + 1) % rim.size()];
      for (int i = 0; i < 3 && !hit; ++i)
        hit = segments_cross(p, q, t[i], t[(i + 1) % 3]);
    }
    for (size_t k = 0; k < rim.size(); ++k) {
      const auto b = barycentric(rim[k], t[0], t[1], t[2]);
      if (b[0] >= -kEps && b[1] >= -kEps && b[2] >= -kEps) {
        hit = true;
        rim_vertex_placed[k] = true;
      }
    }
    const Vec2 centroid{(t[0][0] + t[1][0] + t[2][0]) / 3, (t[0][1] + t[1][1] + t[2][1]) / 3};
    if (!hit && !inside_polygon(rim, centroid)) continue;
    if (cross(t[0], t[1], t[2]) <= 0) {
      e.problem = "the parameterization folds over under the component (a flipped triangle)";
      return e;
    }
    touched.push_back(static_cast<int32_t>(f));
  }
  if (std::find(rim_vertex_placed.begin(), rim_vertex_placed.end(), false) !=
      rim_vertex_placed.end()) {
    e.problem = "the component's rim leaves the patch";
    return e;
  }

  Cdt cdt;
  std::map<int32_t, Cdt::Vertex_handle> handle;
  for (int32_t f : touched) {
    for (int32_t v : tris[f]) {
      if (handle.count(v)) continue;
      Cdt::Vertex_handle h = cdt.insert(K::Point_2(u[v][0], u[v][1]));
      h->info().id = v;
      handle[v] = h;
    }
  }
  for (int32_t f : touched) {
    for (int i = 0; i < 3; ++i)
      cdt.insert_constraint(handle[tris[f][i]], handle[tris[f][(i + 1) % 3]]);
  }
  std::vector<Cdt::Vertex_handle> rim_handles;
  for (size_t k = 0; k < rim.size(); ++k) {
    Cdt::Vertex_handle h = cdt.insert(K::Point_2(rim[k][0], rim[k][1]));
    h->info().rim = static_cast<int32_t>(k);
    rim_handles.push_back(h);
  }
  for (size_t k = 0; k < rim.size(); ++k)
    cdt.insert_constraint(rim_handles[k], rim_handles[(k + 1) % rim.size()]);

  // The touched face holding a 2D point best (largest smallest barycentric coordinate).
  auto holder = [&](const Vec2& p, std::array<double, 3>& bary) -> int32_t {
    int32_t best = kNone;
    double best_min = -1e-7;
    for (int32_t f : touched) {
      const auto t = tri2d(f);
      const auto b = barycentric(p, t[0], t[1], t[2]);
      const double m = std::min({b[0], b[1], b[2]});
      if (m > best_min) {
        best_min = m;
        best = f;
        bary = b;
      }
    }
    return best;
  };

  // Step 7, the remeshing half: rings of free vertices around the rim, where they fit
  // inside the touched faces, so the strip is not a fan of slivers from the rim to the far
  // corners of huge photogrammetric triangles. They lie in original triangles, so the
  // surface and its texture stay exactly as they were.
  {
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300, perimeter = 0;
    for (size_t k = 0; k < rim.size(); ++k) {
      x0 = std::min(x0, rim[k][0]);
      x1 = std::max(x1, rim[k][0]);
      y0 = std::min(y0, rim[k][1]);
      y1 = std::max(y1, rim[k][1]);
      const Vec2& next = rim[(k + 1) % rim.size()];
      perimeter += std::hypot(next[0] - rim[k][0], next[1] - rim[k][1]);
    }
    const double edge = perimeter / static_cast<double>(rim.size());
    std::map<std::pair<int32_t, int32_t>, int> uses;
    for (int32_t f : touched) {
      for (int i = 0; i < 3; ++i) {
        const int32_t a = tris[f][i], b = tris[f][(i + 1) % 3];
        uses[{std::min(a, b), std::max(a, b)}]++;
      }
    }
    std::vector<std::pair<Vec2, Vec2>> outline;
    for (const auto& [ab, count] : uses) {
      if (count == 1) outline.push_back({u[ab.first], u[ab.second]});
    }
    auto segment_distance = [](const Vec2& p, const Vec2& a, const Vec2& b) {
      const double dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy;
      const double t =
          l2 > 0 ? std::clamp(((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2, 0.0, 1.0) : 0.0;
      return std::hypot(p[0] - a[0] - t * dx, p[1] - a[1] - t * dy);
    };
    std::vector<Vec2> placed;
    for (auto [offset, spacing] :
         {std::pair{2.5 * edge, 3.0 * edge}, std::pair{8.0 * edge, 8.0 * edge}}) {
      const double ax = x0 - offset, bx = x1 + offset, ay = y0 - offset, by = y1 + offset;
      const Vec2 corners[4] = {{ax, ay}, {bx, ay}, {bx, by}, {ax, by}};
      for (int side = 0; side < 4; ++side) {
        const Vec2 &a = corners[side], &b = corners[(side + 1) % 4];
        const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
        const int count = std::max(1, static_cast<int>(std::round(len / spacing)));
        for (int i = 0; i < count; ++i) {
          const Vec2 p{a[0] + (b[0] - a[0]) * i / count, a[1] + (b[1] - a[1]) * i / count};
          std::array<double, 3> bary{};
          if (holder(p, bary) == kNone || std::min({bary[0], bary[1], bary[2]}) <= 1e-6) continue;
          bool clear = true;
          for (const auto& [sa, sb] : outline)
            clear = clear && segment_distance(p, sa, sb) >= 0.5 * spacing;
          for (const auto& [id, h] : handle)
            clear = clear && std::hypot(p[0] - u[id][0], p[1] - u[id][1]) >= 0.5 * spacing;
          for (const Vec2& q : placed)
            clear = clear && std::hypot(p[0] - q[0], p[1] - q[1]) >= 0.5 * spacing;
          if (!clear) continue;
          Cdt::Vertex_handle h = cdt.insert(K::Point_2(p[0], p[1]));
          if (h->info().id == kNone && h->info().rim == kNone) h->info().steiner = true;
          placed.push_back(p);
        }
      }
    }
  }

  // Strip vertices: every CDT vertex, with its 3D position.
  std::map<Cdt::Vertex_handle, int32_t> strip_id;
  std::vector<std::pair<double, int32_t>> on_rim;
  for (Cdt::Finite_vertices_iterator v = cdt.finite_vertices_begin();
       v != cdt.finite_vertices_end(); ++v) {
    const Vec2 p{v->point().x(), v->point().y()};
    const double cut =
        v->info().rim >= 0 ? static_cast<double>(v->info().rim) : rim_parameter(rim, p);
    const double param = cut < 0 ? -1.0 : original_place(cut);
    Vec3 pos;
    int32_t face = kNone;
    if (v->info().id >= 0) {
      pos = patch.positions[v->info().id];
      std::array<double, 3> b{};
      face = holder(p, b);
    } else {
      if (param < 0 && !v->info().steiner) {
        e.problem =
            "patch edges cross each other under the component (the parameterization overlaps)";
        return e;
      }
      std::array<double, 3> b{};
      face = holder(p, b);
      if (face == kNone) {
        e.problem = "a rim point falls outside the patch";
        return e;
      }
      const Tri& t = tris[face];
      for (int k = 0; k < 3; ++k) {
        pos[k] = b[0] * patch.positions[t[0]][k] + b[1] * patch.positions[t[1]][k] +
                 b[2] * patch.positions[t[2]][k];
      }
    }
    const auto id = static_cast<int32_t>(e.positions.size());
    strip_id[v] = id;
    e.positions.push_back(pos);
    e.original.push_back(v->info().id);
    if (param >= 0) {
      on_rim.push_back({param, id});
      e.rim_face.push_back(face);  // reordered below
    }
  }
  // Rim vertices in ∂q order (rim_face follows its vertex).
  std::vector<std::pair<double, std::pair<int32_t, int32_t>>> order;
  for (size_t i = 0; i < on_rim.size(); ++i)
    order.push_back({on_rim[i].first, {on_rim[i].second, e.rim_face[i]}});
  std::sort(order.begin(), order.end());
  // Points a rounding error apart on the rim (a rim vertex sitting on a patch edge, and
  // that edge's intersection with the rim) are one point: keep the first, preferring an
  // original vertex, and let the strip use it. Params wrap around: n is param 0 again.
  const double n_rim = static_cast<double>(n);
  std::vector<int32_t> same_as(e.positions.size());
  for (size_t i = 0; i < same_as.size(); ++i)
    same_as[i] = static_cast<int32_t>(i);
  e.rim_face.clear();
  for (const auto& [param, vf] : order) {
    double p = param;
    if (n_rim - p < 1e-9) p = 0;  // the end of the last edge is the first vertex
    if (!e.rim.empty() && std::abs(p - e.rim_param.back()) < 1e-9) {
      const int32_t a = e.rim.back(), b = vf.first;
      if (e.original[a] == kNone && e.original[b] != kNone) {
        same_as[a] = b;
        e.rim.back() = b;
      } else {
        same_as[b] = a;
      }
      continue;
    }
    if (!e.rim.empty() && p == 0 && e.rim_param.front() == 0) {
      same_as[vf.first] = e.rim.front();
      continue;
    }
    e.rim_param.push_back(p);
    e.rim.push_back(vf.first);
    e.rim_face.push_back(vf.second);
  }
  if (!e.rim.empty() && n_rim - e.rim_param.back() < 1e-9) {  // wrapped onto the first
    same_as[e.rim.back()] = e.rim.front();
    e.rim.pop_back();
    e.rim_param.pop_back();
    e.rim_face.pop_back();
  }

  e.rim_vertex_place = place;
  e.rim_vertex_entry.assign(n, kNone);
  for (size_t k = 0, i = 0; k < n; ++k) {
    while (i < e.rim_param.size() && e.rim_param[i] < place[k])
      ++i;
    if (i < e.rim_param.size() && e.rim_param[i] == place[k])
      e.rim_vertex_entry[k] = static_cast<int32_t>(i);
  }

  // Strip triangles: inside a touched face and outside ∂q.
  for (Cdt::Finite_faces_iterator f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    Vec2 c{0, 0};
    for (int i = 0; i < 3; ++i) {
      c[0] += f->vertex(i)->point().x() / 3;
      c[1] += f->vertex(i)->point().y() / 3;
    }
    if (inside_polygon(rim, c)) continue;
    std::array<double, 3> b{};
    const int32_t face = holder(c, b);
    if (face == kNone || std::min({b[0], b[1], b[2]}) < 0) continue;  // outside the touched region
    Tri t{};
    std::array<Vec2, 3> uv{};
    const auto orig = tri2d(face);
    for (int i = 0; i < 3; ++i) {
      t[i] = strip_id.at(f->vertex(i));
      const Vec2 p{f->vertex(i)->point().x(), f->vertex(i)->point().y()};
      const auto w = barycentric(p, orig[0], orig[1], orig[2]);
      for (int k = 0; k < 2; ++k) {
        uv[i][k] =
            w[0] * face_uv[face][0][k] + w[1] * face_uv[face][1][k] + w[2] * face_uv[face][2][k];
      }
      // Original corners keep their texture coordinates exactly.
      for (int j = 0; j < 3; ++j) {
        if (f->vertex(i)->info().id == tris[face][j]) uv[i] = face_uv[face][j];
      }
    }
    for (int32_t& v : t) {
      while (same_as[v] != v)
        v = same_as[v];
    }
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;  // collapsed by the merge above
    e.strip.push_back(t);
    e.strip_face.push_back(face);
    e.strip_uv.push_back(uv);
  }
  e.replaced_faces = touched;
  return e;
}

}  // namespace semanticmesh::fusion::detail
