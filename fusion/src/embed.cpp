#include "embed.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "plane2d.hpp"
#include "strip_cdt.hpp"

namespace semanticmesh::fusion::detail {
namespace {

constexpr double kEps = 1e-9;

// Edges of `faces` that only one of them has: where the remeshed region meets the rest.
std::vector<Segment> region_outline(const std::vector<Tri>& tris, const std::vector<Vec2>& u,
                                    const std::vector<int32_t>& faces) {
  std::map<std::pair<int32_t, int32_t>, int> uses;
  for (int32_t f : faces) {
    for (int i = 0; i < 3; ++i) {
      const int32_t a = tris[f][i], b = tris[f][(i + 1) % 3];
      uses[{std::min(a, b), std::max(a, b)}]++;
    }
  }
  std::vector<Segment> outline;
  for (const auto& [ab, count] : uses) {
    if (count == 1) outline.push_back({u[ab.first], u[ab.second]});
  }
  return outline;
}

}  // namespace

Embedding embed_rim(const PatchGeometry& patch, const std::vector<Vec2>& u,
                    const std::vector<std::array<Vec2, 3>>& face_uv,
                    const std::vector<Vec2>& rim_in, const std::vector<bool>& remeshable,
                    size_t max_added_faces, EmbedMode mode,
                    const std::vector<bool>& holds_component) {
  Embedding e;
  const auto& tris = patch.triangles;
  // Step 7, the collapsing half, done before cutting so the slivers are never made: a rim
  // vertex a hair from a patch vertex moves onto it, and a patch vertex a hair from a rim
  // edge is threaded onto the rim. A hair is 0.2 of the rim's mean edge. The rim moves
  // by less than that; the original surface not at all.
  const size_t n = rim_in.size();
  const double hair = 0.2 * mean_edge(rim_in);
  std::vector<Vec2> moved = rim_in;
  std::vector<bool> on_rim_already(patch.positions.size(), false);
  // The patch's vertices and faces in u, bucketed: every search below is local.
  const double cell = std::max(mean_edge(rim_in), 1e-9);
  Grid2 vertex_grid(cell), face_grid(cell);
  for (size_t v = 0; v < u.size(); ++v)
    vertex_grid.insert(static_cast<int32_t>(v), u[v], u[v]);
  for (size_t f = 0; f < tris.size(); ++f) {
    const auto [lo, hi] = bounds({u[tris[f][0]], u[tris[f][1]], u[tris[f][2]]});
    face_grid.insert(static_cast<int32_t>(f), lo, hi);
  }
  auto around = [](const Vec2& p, double r) {
    return std::pair<Vec2, Vec2>{Vec2{p[0] - r, p[1] - r}, Vec2{p[0] + r, p[1] + r}};
  };
  for (size_t k = 0; k < n; ++k) {
    int32_t best = kNone;
    double best_d = hair;
    const auto [lo, hi] = around(rim_in[k], hair);
    for (const int32_t v : vertex_grid.query(lo, hi)) {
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
    {
      const auto [lo, hi] = around(q, 0);
      for (const int32_t v : vertex_grid.query(lo, hi))
        snapped = snapped || u[v] == q;
    }
    if (snapped) continue;
    const Vec2 dir{ax / len, ay / len};
    const double original_here = (q[0] - prev[0]) * dir[0] + (q[1] - prev[1]) * dir[1];
    double here = original_here;
    const auto [near_lo, near_hi] = around(q, hair);
    for (const int32_t f : face_grid.query(near_lo, near_hi)) {
      const Tri& t = tris[f];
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
  std::vector<std::vector<int32_t>> near_edges(u.size());  // rim edges within a hair
  for (size_t k = 0; k < n; ++k) {
    const auto [lo, hi] = bounds({moved[k], moved[(k + 1) % n]});
    for (const int32_t v :
         vertex_grid.query({lo[0] - hair, lo[1] - hair}, {hi[0] + hair, hi[1] + hair}))
      near_edges[v].push_back(static_cast<int32_t>(k));
  }
  for (size_t v = 0; v < u.size(); ++v) {
    if (on_rim_already[v] || !std::isfinite(u[v][0])) continue;
    for (const int32_t k : near_edges[v]) {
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
    // Between the places of the edge's ends, which may have slid: k + t could fall
    // behind a vertex that slid back onto edge k, and the rim's order would swap there.
    const double next_place = k + 1 < n ? place[k + 1] : static_cast<double>(n);
    for (const auto& [t, v] : inserts[k]) {
      rim.push_back(u[v]);
      rim_place.push_back(place[k] + t * (next_place - place[k]));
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
  Grid2 rim_edges(cell), rim_points(cell);
  Vec2 rim_lo{1e300, 1e300}, rim_hi{-1e300, -1e300};
  for (size_t k = 0; k < rim.size(); ++k) {
    const auto [lo, hi] = bounds({rim[k], rim[(k + 1) % rim.size()]});
    rim_edges.insert(static_cast<int32_t>(k), lo, hi);
    rim_points.insert(static_cast<int32_t>(k), rim[k], rim[k]);
    rim_lo = {std::min(rim_lo[0], lo[0]), std::min(rim_lo[1], lo[1])};
    rim_hi = {std::max(rim_hi[0], hi[0]), std::max(rim_hi[1], hi[1])};
  }
  for (size_t f = 0; f < tris.size(); ++f) {
    const auto t = tri2d(static_cast<int32_t>(f));
    bool finite = true;
    for (const Vec2& p : t)
      finite = finite && std::isfinite(p[0]) && std::isfinite(p[1]);
    if (!finite) continue;
    const auto [lo, hi] = bounds({t[0], t[1], t[2]});
    if (hi[0] < rim_lo[0] || hi[1] < rim_lo[1] || lo[0] > rim_hi[0] || lo[1] > rim_hi[1])
      continue;  // nowhere near the rim
    bool hit = false;
    for (const int32_t k : rim_edges.query(lo, hi)) {
      const Vec2 &p = rim[k], &q = rim[(k + 1) % rim.size()];
      for (int i = 0; i < 3 && !hit; ++i)
        hit = segments_cross(p, q, t[i], t[(i + 1) % 3]);
      if (hit) break;
    }
    for (const int32_t k : rim_points.query(lo, hi)) {
      const auto b = barycentric(rim[k], t[0], t[1], t[2]);
      if (b[0] >= -kEps && b[1] >= -kEps && b[2] >= -kEps) {
        hit = true;
        rim_vertex_placed[k] = true;
      }
    }
    const Vec2 centroid{(t[0][0] + t[1][0] + t[2][0]) / 3, (t[0][1] + t[1][1] + t[2][1]) / 3};
    if (!hit && !inside_polygon(rim, centroid)) continue;
    if (!hit) {  // wholly inside ∂q: the component replaces it, whatever its shape
      e.inside_faces.push_back(static_cast<int32_t>(f));
      continue;
    }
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

  e.touched_faces = touched;
  const bool keep_edges = mode == EmbedMode::KeepOriginalEdges;
  // Step 7 remeshes the touched faces together with their neighbours across an edge, so
  // the long edges of big photogrammetric triangles next to the rim can be split; the
  // neighbours' far edges stay. Neighbours that hold a component, turn away (roof, corner)
  // or fold over in u stay as they are.
  std::vector<int32_t> region = touched;
  if (keep_edges) {
    std::vector<bool> in_touched(tris.size(), false);
    for (int32_t f : touched)
      in_touched[f] = true;
    for (int32_t f : e.inside_faces)
      in_touched[f] = true;  // removed with the component, never part of the strip
    std::map<std::pair<int32_t, int32_t>, std::vector<int32_t>> faces_of_edge;
    for (size_t f = 0; f < tris.size(); ++f) {
      for (int i = 0; i < 3; ++i) {
        const int32_t a = tris[f][i], b = tris[f][(i + 1) % 3];
        faces_of_edge[{std::min(a, b), std::max(a, b)}].push_back(static_cast<int32_t>(f));
      }
    }
    std::vector<bool> added(tris.size(), false);
    for (int32_t f : touched) {
      for (int i = 0; i < 3; ++i) {
        const int32_t a = tris[f][i], b = tris[f][(i + 1) % 3];
        for (int32_t g : faces_of_edge[{std::min(a, b), std::max(a, b)}]) {
          if (in_touched[g] || added[g] || !remeshable[g]) continue;
          const auto t = tri2d(g);
          bool finite = true;
          for (const Vec2& p : t)
            finite = finite && std::isfinite(p[0]) && std::isfinite(p[1]);
          if (!finite || cross(t[0], t[1], t[2]) <= 0) continue;
          added[g] = true;
          region.push_back(g);
        }
      }
    }
  }

  Cdt cdt;
  // ∂q into the CDT as a closed constraint, after the patch's part; false when
  // constraints that crossed each other made a vertex off the rim (only the rim may cross
  // patch edges: the parameterization overlaps there).
  auto insert_rim = [&] {
    std::vector<Cdt::Vertex_handle> rim_handles;
    for (size_t k = 0; k < rim.size(); ++k) {
      Cdt::Vertex_handle h = cdt.insert(K::Point_2(rim[k][0], rim[k][1]));
      h->info().rim = static_cast<int32_t>(k);
      rim_handles.push_back(h);
    }
    for (size_t k = 0; k < rim.size(); ++k)
      cdt.insert_constraint(rim_handles[k], rim_handles[(k + 1) % rim.size()]);
    for (Cdt::Finite_vertices_iterator v = cdt.finite_vertices_begin();
         v != cdt.finite_vertices_end(); ++v) {
      if (v->info().id == kNone && v->info().rim == kNone &&
          rim_parameter(rim, to_vec2(v->point())) < 0)
        return false;
    }
    return true;
  };
  // Builds the CDT of `faces` with the rim inserted; false when patch edges cross (the
  // parameterization overlaps there).
  auto build = [&](const std::vector<int32_t>& faces) {
    cdt.clear();
    std::map<int32_t, Cdt::Vertex_handle> handle;
    for (int32_t f : faces) {
      for (int32_t v : tris[f]) {
        if (handle.count(v)) continue;
        Cdt::Vertex_handle h = cdt.insert(K::Point_2(u[v][0], u[v][1]));
        h->info().id = v;
        handle[v] = h;
      }
    }
    for (int32_t f : faces) {
      for (int i = 0; i < 3; ++i)
        cdt.insert_constraint(handle[tris[f][i]], handle[tris[f][(i + 1) % 3]]);
    }
    return insert_rim();
  };
  // Retriangulate: the whole patch but its components' faces and the faces folded in u;
  // only the region's outline (shared with the faces that stay) and the rim constrain it.
  auto build_free = [&](const std::vector<int32_t>& faces) {
    cdt.clear();
    std::map<int32_t, Cdt::Vertex_handle> handle;
    std::map<std::pair<int32_t, int32_t>, int> uses;
    for (int32_t f : faces) {
      for (int i = 0; i < 3; ++i) {
        const int32_t v = tris[f][i], w = tris[f][(i + 1) % 3];
        uses[{std::min(v, w), std::max(v, w)}]++;
        if (handle.count(v)) continue;
        Cdt::Vertex_handle h = cdt.insert(K::Point_2(u[v][0], u[v][1]));
        h->info().id = v;
        handle[v] = h;
      }
    }
    for (const auto& [vw, count] : uses) {
      if (count == 1) cdt.insert_constraint(handle[vw.first], handle[vw.second]);
    }
    return insert_rim();
  };
  if (keep_edges) {
    if (!build(region)) {
      region = touched;  // a neighbour overlaps in u: remesh the touched faces alone
      if (!build(region)) {
        e.problem =
            "patch edges cross each other under the component (the parameterization overlaps)";
        return e;
      }
    }
  } else {
    std::vector<bool> in_region(tris.size(), false);
    for (int32_t f : touched)
      in_region[f] = true;
    for (int32_t f : e.inside_faces)
      in_region[f] = true;
    for (size_t f = 0; f < tris.size(); ++f) {
      if (in_region[f] || (!holds_component.empty() && holds_component[f])) continue;
      const auto t = tri2d(static_cast<int32_t>(f));
      bool finite = true;
      for (const Vec2& p : t)
        finite = finite && std::isfinite(p[0]) && std::isfinite(p[1]);
      if (!finite || cross(t[0], t[1], t[2]) <= 0) continue;
      in_region[f] = true;
      region.push_back(static_cast<int32_t>(f));
    }
    if (!build_free(region)) {
      e.problem = "the patch's outline crosses itself in u (the parameterization overlaps)";
      return e;
    }
  }

  // The region face holding a 2D point best (largest smallest barycentric coordinate).
  Grid2 region_grid(cell);  // by position in `region`, so ties keep region's order
  for (size_t i = 0; i < region.size(); ++i) {
    const auto t = tri2d(region[i]);
    const auto [lo, hi] = bounds({t[0], t[1], t[2]});
    region_grid.insert(static_cast<int32_t>(i), lo, hi);
  }
  auto holder = [&](const Vec2& p, std::array<double, 3>& bary) -> int32_t {
    int32_t best = kNone;
    double best_min = -1e-7;
    // Within a hair of the point: a face holding it within the tolerance below.
    for (const int32_t i :
         region_grid.query({p[0] - 1e-6, p[1] - 1e-6}, {p[0] + 1e-6, p[1] + 1e-6})) {
      const int32_t f = region[i];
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

  auto in_strip = [&](const Vec2& c) {
    std::array<double, 3> b{};
    const int32_t face = holder(c, b);
    return face != kNone && std::min({b[0], b[1], b[2]}) >= 0 && !inside_polygon(rim, c);
  };
  if (keep_edges) {
    refine_strip(cdt, rim, region_outline(tris, u, region), 0.5 * mean_edge(rim), region.size(),
                 max_added_faces, in_strip);
  } else {
    // No refinement: the faces the Delaunay triangulation makes are the result. A face
    // of the free triangulation may span several original faces, so its centroid alone
    // does not say it lies in the region (where the region's vertices are cocircular, a
    // Delaunay tie can put one across a notch of the outline): its edges' midpoints must
    // lie in region faces too.
    for (Cdt::Finite_faces_iterator f = cdt.finite_faces_begin(); f != cdt.finite_faces_end();
         ++f) {
      std::array<Vec2, 3> p{};
      for (int i = 0; i < 3; ++i)
        p[i] = to_vec2(f->vertex(i)->point());
      // A sliver of rounding-error area between nearly collinear outline points lies
      // outside the region (where the outline bends in by a rounding error).
      double longest = 0;
      for (int i = 0; i < 3; ++i)
        longest =
            std::max(longest, std::hypot(p[(i + 1) % 3][0] - p[i][0], p[(i + 1) % 3][1] - p[i][1]));
      bool in = std::abs(cross(p[0], p[1], p[2])) > 1e-12 * longest * longest &&
                in_strip({(p[0][0] + p[1][0] + p[2][0]) / 3, (p[0][1] + p[1][1] + p[2][1]) / 3});
      for (int i = 0; i < 3 && in; ++i) {
        const Vec2 mid{(p[i][0] + p[(i + 1) % 3][0]) / 2, (p[i][1] + p[(i + 1) % 3][1]) / 2};
        std::array<double, 3> b{};
        in = holder(mid, b) != kNone;
      }
      f->set_in_domain(in);
    }
  }

  // Strip vertices: every CDT vertex, with its 3D position.
  std::map<Cdt::Vertex_handle, int32_t> strip_id;
  std::vector<std::pair<double, int32_t>> on_rim;
  for (Cdt::Finite_vertices_iterator v = cdt.finite_vertices_begin();
       v != cdt.finite_vertices_end(); ++v) {
    const Vec2 p = to_vec2(v->point());
    const double cut = v->info().rim >= 0  ? static_cast<double>(v->info().rim)
                       : v->info().steiner ? -1.0
                                           : rim_parameter(rim, p);
    const double param = cut < 0 ? -1.0 : original_place(cut);
    Vec3 pos;
    int32_t face = kNone;
    if (v->info().id >= 0) {
      pos = patch.positions[v->info().id];
      std::array<double, 3> b{};
      face = holder(p, b);
    } else {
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
    e.plane.push_back(p);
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

  // Strip triangles: inside a region face and outside ∂q.
  for (Cdt::Finite_faces_iterator f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    Vec2 c{0, 0};
    for (int i = 0; i < 3; ++i) {
      const Vec2 q = to_vec2(f->vertex(i)->point());
      c[0] += q[0] / 3;
      c[1] += q[1] / 3;
    }
    std::array<double, 3> b{};
    const int32_t face = holder(c, b);
    if (face == kNone) continue;
    Tri t{};
    std::array<Vec2, 3> uv{};
    const auto orig = tri2d(face);
    for (int i = 0; i < 3; ++i) {
      t[i] = strip_id.at(f->vertex(i));
      const Vec2 p = to_vec2(f->vertex(i)->point());
      // Kept edges: the new triangle lies in `face`. Re-triangulated, it may span several
      // original faces: each corner takes its texture coordinate from the original face
      // under the triangle next to that corner, so a corner never reads a face it is not on.
      int32_t src = face;
      auto corner_tri = orig;
      if (!keep_edges) {
        const Vec2 q{p[0] + 0.01 * (c[0] - p[0]), p[1] + 0.01 * (c[1] - p[1])};
        std::array<double, 3> bq{};
        if (const int32_t g = holder(q, bq); g != kNone) {
          src = g;
          corner_tri = tri2d(g);
        }
      }
      const auto w = barycentric(p, corner_tri[0], corner_tri[1], corner_tri[2]);
      for (int k = 0; k < 2; ++k) {
        uv[i][k] =
            w[0] * face_uv[src][0][k] + w[1] * face_uv[src][1][k] + w[2] * face_uv[src][2][k];
      }
      // Original corners keep their texture coordinates exactly.
      for (int j = 0; j < 3; ++j) {
        if (f->vertex(i)->info().id == tris[src][j]) uv[i] = face_uv[src][j];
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
  e.replaced_faces = region;
  return e;
}

}  // namespace semanticmesh::fusion::detail
