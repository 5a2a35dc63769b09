#include "embed.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>

#include "plane2d.hpp"
#include "semanticmesh/core/vec_math.hpp"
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

// The patch's vertices and faces in u, bucketed: every search below is local.
struct PatchInU {
  const PatchGeometry& patch;
  const std::vector<Vec2>& u;
  double cell;
  Grid2 vertices, faces;

  PatchInU(const PatchGeometry& p, const std::vector<Vec2>& uv, double cell_size)
      : patch(p), u(uv), cell(cell_size), vertices(cell_size), faces(cell_size) {
    for (size_t v = 0; v < u.size(); ++v)
      vertices.insert(static_cast<int32_t>(v), u[v], u[v]);
    for (size_t f = 0; f < patch.triangles.size(); ++f) {
      const auto t = tri(static_cast<int32_t>(f));
      const auto [lo, hi] = bounds({t[0], t[1], t[2]});
      faces.insert(static_cast<int32_t>(f), lo, hi);
    }
  }
  std::array<Vec2, 3> tri(int32_t f) const {
    const Tri& t = patch.triangles[f];
    return {u[t[0]], u[t[1]], u[t[2]]};
  }
  bool finite(int32_t f) const {
    for (const Vec2& p : tri(f)) {
      if (!std::isfinite(p[0]) || !std::isfinite(p[1])) return false;
    }
    return true;
  }
};

std::pair<Vec2, Vec2> around(const Vec2& p, double r) {
  return {Vec2{p[0] - r, p[1] - r}, Vec2{p[0] + r, p[1] + r}};
}

// ∂q as it will be cut: the given rim after step 7's collapsing half, with patch
// vertices threaded onto it.
struct CutRim {
  size_t n = 0;                      // vertices of ∂q as given
  std::vector<double> vertex_place;  // where on ∂q (k + t) given vertex k went
  std::vector<Vec2> points;          // the cut rim
  std::vector<double> point_place;   // each point's place on ∂q (k + t)

  // A place on the cut rim (edge j at fraction t) as a place on ∂q.
  double original_place(double cut) const {
    const auto j = static_cast<size_t>(std::floor(cut));
    const double t = cut - static_cast<double>(j);
    const double from = point_place[j % points.size()];
    const double to = j + 1 < points.size() ? point_place[j + 1] : static_cast<double>(n);
    return from + t * (to - from);
  }
};

// Step 7, the collapsing half, done before cutting so the slivers are never made: a rim
// vertex a hair from a patch vertex moves onto it. `on_rim` marks the patch vertices used.
std::vector<Vec2> snap_rim_vertices(const PatchInU& in, const std::vector<Vec2>& rim, double hair,
                                    std::vector<bool>& on_rim) {
  std::vector<Vec2> moved = rim;
  for (size_t k = 0; k < rim.size(); ++k) {
    int32_t best = kNone;
    double best_d = hair;
    const auto [lo, hi] = around(rim[k], hair);
    for (const int32_t v : in.vertices.query(lo, hi)) {
      if (on_rim[v] || !std::isfinite(in.u[v][0])) continue;
      const double d = std::hypot(in.u[v][0] - rim[k][0], in.u[v][1] - rim[k][1]);
      if (d < best_d) {
        best_d = d;
        best = static_cast<int32_t>(v);
      }
    }
    if (best != kNone) {
      moved[k] = in.u[best];
      on_rim[best] = true;
    }
  }
  return moved;
}

// A corner of a bent rim (its apex over the edge it is made for) a hair from a sharp
// patch edge - its two faces turned more than 30 degrees from each other - moves onto the
// nearest one: seated a few millimetres beside the crease, the component's end would
// fold through the face on the crease's other side.
void snap_corners_to_creases(const PatchInU& in, const std::vector<bool>& corners, double hair,
                             std::vector<Vec2>& moved) {
  const auto& tris = in.patch.triangles;
  const auto& pos = in.patch.positions;
  const auto unit_normal = [&](int32_t f) {
    const Tri& t = tris[f];
    return semanticmesh::normalized(semanticmesh::cross(semanticmesh::sub(pos[t[1]], pos[t[0]]),
                                                        semanticmesh::sub(pos[t[2]], pos[t[0]])));
  };
  for (size_t k = 0; k < moved.size() && k < corners.size(); ++k) {
    if (!corners[k]) continue;
    const Vec2 q = moved[k];
    const auto [lo, hi] = around(q, hair);
    std::map<std::pair<int32_t, int32_t>, std::vector<int32_t>> faces_of_edge;
    for (const int32_t f : in.faces.query(lo, hi)) {
      if (!in.finite(f)) continue;
      for (int i = 0; i < 3; ++i)
        faces_of_edge[std::minmax(tris[f][i], tris[f][(i + 1) % 3])].push_back(f);
    }
    double best = hair;
    Vec2 to = q;
    for (const auto& [ab, faces] : faces_of_edge) {
      if (faces.size() != 2 || semanticmesh::dot(unit_normal(faces[0]), unit_normal(faces[1])) >
                                   std::cos(std::numbers::pi / 6))
        continue;
      const Vec2 &a = in.u[ab.first], &b = in.u[ab.second];
      const double dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy;
      if (l2 == 0) continue;
      const double t = std::clamp(((q[0] - a[0]) * dx + (q[1] - a[1]) * dy) / l2, 0.0, 1.0);
      const Vec2 p{a[0] + t * dx, a[1] + t * dy};
      const double d = std::hypot(p[0] - q[0], p[1] - q[1]);
      if (d < best) {
        best = d;
        to = p;
      }
    }
    moved[k] = to;
  }
}

// A rim vertex between two collinear rim edges may slide along them: where a patch edge
// crosses the rim a hair from it, it steps away, so no tiny rim edge is cut. The rim's
// shape does not change; corners and vertex 0 stay. Returns where on the original rim
// (k + t) each vertex k went; the component's rest shape follows it.
std::vector<double> slide_rim_vertices(const PatchInU& in, const std::vector<Vec2>& rim_in,
                                       double hair, const std::vector<bool>& corners,
                                       std::vector<Vec2>& moved) {
  const size_t n = rim_in.size();
  const auto& u = in.u;
  std::vector<double> place(n);
  for (size_t k = 0; k < n; ++k)
    place[k] = static_cast<double>(k);
  for (size_t k = 1; k < n; ++k) {
    if (k < corners.size() && corners[k]) continue;
    const Vec2 &prev = moved[k - 1], &next = moved[(k + 1) % n];
    Vec2& q = moved[k];
    const double ax = next[0] - prev[0], ay = next[1] - prev[1], len = std::hypot(ax, ay);
    if (len == 0 || std::abs(ax * (q[1] - prev[1]) - ay * (q[0] - prev[0])) > 1e-9 * len * len)
      continue;
    bool snapped = false;
    {
      const auto [lo, hi] = around(q, 0);
      for (const int32_t v : in.vertices.query(lo, hi))
        snapped = snapped || u[v] == q;
    }
    if (snapped) continue;
    const Vec2 dir{ax / len, ay / len};
    const double original_here = (q[0] - prev[0]) * dir[0] + (q[1] - prev[1]) * dir[1];
    double here = original_here;
    const auto [near_lo, near_hi] = around(q, hair);
    for (const int32_t f : in.faces.query(near_lo, near_hi)) {
      const Tri& t = in.patch.triangles[f];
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
  return place;
}

// Step 7's collapsing half, the other way: a patch vertex a hair from a rim edge (away
// from its ends) is threaded onto the rim. Returns the rim as cut.
CutRim thread_onto_rim(const PatchInU& in, const std::vector<Vec2>& moved,
                       std::vector<double> place, double hair, std::vector<bool>& on_rim) {
  const size_t n = moved.size();
  const auto& u = in.u;
  std::vector<std::vector<std::pair<double, int32_t>>> inserts(n);
  std::vector<std::vector<int32_t>> near_edges(u.size());  // rim edges within a hair
  for (size_t k = 0; k < n; ++k) {
    const auto [lo, hi] = bounds({moved[k], moved[(k + 1) % n]});
    for (const int32_t v :
         in.vertices.query({lo[0] - hair, lo[1] - hair}, {hi[0] + hair, hi[1] + hair}))
      near_edges[v].push_back(static_cast<int32_t>(k));
  }
  for (size_t v = 0; v < u.size(); ++v) {
    if (on_rim[v] || !std::isfinite(u[v][0])) continue;
    for (const int32_t k : near_edges[v]) {
      const Vec2 &a = moved[k], &b = moved[(k + 1) % n];
      const double dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy;
      if (l2 == 0) continue;
      const double t = ((u[v][0] - a[0]) * dx + (u[v][1] - a[1]) * dy) / l2;
      if (t < 0.15 || t > 0.85) continue;
      if (std::hypot(u[v][0] - a[0] - t * dx, u[v][1] - a[1] - t * dy) < hair) {
        inserts[k].push_back({t, static_cast<int32_t>(v)});
        on_rim[v] = true;
        break;
      }
    }
  }
  CutRim cut;
  cut.n = n;
  for (size_t k = 0; k < n; ++k) {
    cut.points.push_back(moved[k]);
    cut.point_place.push_back(place[k]);
    std::sort(inserts[k].begin(), inserts[k].end());
    // Between the places of the edge's ends, which may have slid: k + t could fall
    // behind a vertex that slid back onto edge k, and the rim's order would swap there.
    const double next_place = k + 1 < n ? place[k + 1] : static_cast<double>(n);
    for (const auto& [t, v] : inserts[k]) {
      cut.points.push_back(u[v]);
      cut.point_place.push_back(place[k] + t * (next_place - place[k]));
    }
  }
  cut.vertex_place = std::move(place);
  return cut;
}

// Where segment pq crosses segment ab properly (no endpoint on the other's line), as the
// fraction along pq; negative when it does not.
double proper_crossing(const Vec2& p, const Vec2& q, const Vec2& a, const Vec2& b) {
  const auto sign = [](double v) { return v > 0 ? 1 : v < 0 ? -1 : 0; };
  if (sign(orient2d(a, b, p)) * sign(orient2d(a, b, q)) != -1 ||
      sign(orient2d(p, q, a)) * sign(orient2d(p, q, b)) != -1)
    return -1;
  const double den = (q[0] - p[0]) * (b[1] - a[1]) - (q[1] - p[1]) * (b[0] - a[0]);
  return ((a[0] - p[0]) * (b[1] - a[1]) - (a[1] - p[1]) * (b[0] - a[0])) / den;
}

// Step 5's resampling of the library rim to the local edge length: no stretch of the rim
// between the points the strip will have there (the rim's vertices, the patch vertices
// threaded onto it, its crossings with patch edges) is longer than 1.5 times the median
// edge in u of the faces it runs over; longer ones get evenly spaced points. A library
// rim coarser than the mesh (a 4-vertex panel, a coarse door), or one running along a
// big photogrammetric triangle, then meets the strip with edges of the mesh's size: the
// refinement, which never splits the rim, could not mend that later. The component's
// rim is split at the new points as at the crossings (split_rim.hpp).
void resample_to_local_edges(const PatchInU& in, CutRim& cut) {
  const size_t m = cut.points.size();
  std::vector<std::vector<double>> stops(m);  // per rim segment: its crossings, 0 and 1
  std::vector<double> lengths;
  std::vector<bool> measured(in.patch.triangles.size(), false);
  for (size_t j = 0; j < m; ++j) {
    const Vec2 &p = cut.points[j], &q = cut.points[(j + 1) % m];
    const auto [lo, hi] = bounds({p, q});
    stops[j] = {0.0, 1.0};
    bool along_edge = false;
    for (const int32_t f : in.faces.query(lo, hi)) {
      if (!in.finite(f)) continue;
      const auto t = in.tri(f);
      for (int i = 0; i < 3; ++i) {
        const Vec2 &a = t[i], &b = t[(i + 1) % 3];
        const double l = std::hypot(b[0] - a[0], b[1] - a[1]);
        if (!measured[f]) lengths.push_back(l);
        if (const double at = proper_crossing(p, q, a, b); at > 0 && at < 1) stops[j].push_back(at);
        // The rim threaded along a patch edge: that edge is the strip's, and a point on
        // it (a rounding error off) would make a sliver the strip loses.
        along_edge = along_edge || (std::abs(orient2d(a, b, p)) <= 1e-9 * l * l &&
                                    std::abs(orient2d(a, b, q)) <= 1e-9 * l * l);
      }
      measured[f] = true;
    }
    if (along_edge) stops[j] = {0.0};
  }
  const double longest = 1.5 * upper_median(lengths, 0);
  if (!(longest > 0)) return;
  CutRim out;
  out.n = cut.n;
  out.vertex_place = cut.vertex_place;
  for (size_t j = 0; j < m; ++j) {
    const Vec2 &p = cut.points[j], &q = cut.points[(j + 1) % m];
    const double from = cut.point_place[j];
    const double to = j + 1 < m ? cut.point_place[j + 1] : static_cast<double>(cut.n);
    out.points.push_back(p);
    out.point_place.push_back(from);
    const double length = std::hypot(q[0] - p[0], q[1] - p[1]);
    std::sort(stops[j].begin(), stops[j].end());
    for (size_t i = 0; i + 1 < stops[j].size(); ++i) {
      const double gap = (stops[j][i + 1] - stops[j][i]) * length;
      if (!(gap > longest)) continue;
      const auto pieces = static_cast<int>(std::ceil(gap / longest));
      for (int k = 1; k < pieces; ++k) {
        const double t = stops[j][i] + (stops[j][i + 1] - stops[j][i]) * k / pieces;
        out.points.push_back({p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])});
        out.point_place.push_back(from + t * (to - from));
      }
    }
  }
  cut = std::move(out);
}

// Which faces the rim touches (crossed by a rim edge, holding a rim vertex), and which
// lie wholly inside it (into e.inside_faces). Sets e.problem when the rim leaves the
// patch or the parameterization folds where the rim is.
std::vector<int32_t> touched_faces(const PatchInU& in, const std::vector<Vec2>& rim, Embedding& e) {
  std::vector<int32_t> touched;
  std::vector<bool> rim_vertex_placed(rim.size(), false);
  Grid2 rim_edges(in.cell), rim_points(in.cell);
  Vec2 rim_lo{1e300, 1e300}, rim_hi{-1e300, -1e300};
  for (size_t k = 0; k < rim.size(); ++k) {
    const auto [lo, hi] = bounds({rim[k], rim[(k + 1) % rim.size()]});
    rim_edges.insert(static_cast<int32_t>(k), lo, hi);
    rim_points.insert(static_cast<int32_t>(k), rim[k], rim[k]);
    rim_lo = {std::min(rim_lo[0], lo[0]), std::min(rim_lo[1], lo[1])};
    rim_hi = {std::max(rim_hi[0], hi[0]), std::max(rim_hi[1], hi[1])};
  }
  for (size_t f = 0; f < in.patch.triangles.size(); ++f) {
    if (!in.finite(static_cast<int32_t>(f))) continue;
    const auto t = in.tri(static_cast<int32_t>(f));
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
    if (!hit && !ring_contains(rim, centroid)) continue;
    if (!hit) {  // wholly inside ∂q: the component replaces it, whatever its shape
      e.inside_faces.push_back(static_cast<int32_t>(f));
      continue;
    }
    if (orient2d(t[0], t[1], t[2]) <= 0) {
      e.problem = {Failure::ParameterizationOverlaps,
                   "the parameterization folds over under the component (a flipped triangle)"};
      return {};
    }
    touched.push_back(static_cast<int32_t>(f));
  }
  if (std::find(rim_vertex_placed.begin(), rim_vertex_placed.end(), false) !=
      rim_vertex_placed.end())
    e.problem = {Failure::RimLeavesThePatch, "the component's rim leaves the patch"};
  return touched;
}

// Step 7 remeshes the touched faces together with their neighbours across an edge, so
// the long edges of big photogrammetric triangles next to the rim can be split; the
// neighbours' far edges stay. Neighbours that hold a component, turn away (roof, corner)
// or fold over in u stay as they are.
std::vector<int32_t> grow_region(const PatchInU& in, const std::vector<int32_t>& touched,
                                 const std::vector<int32_t>& inside,
                                 const std::function<bool(int32_t)>& remeshable) {
  const auto& tris = in.patch.triangles;
  std::vector<int32_t> region = touched;
  std::vector<bool> in_touched(tris.size(), false);
  for (int32_t f : touched)
    in_touched[f] = true;
  for (int32_t f : inside)
    in_touched[f] = true;  // removed with the component, never part of the strip
  // The faces round each vertex, ascending (a counting sort, not a map of all the
  // patch's edges: only the touched faces' neighbours are asked for).
  std::vector<int32_t> first(in.patch.positions.size() + 1, 0);
  for (const Tri& t : tris) {
    for (int32_t v : t)
      ++first[v + 1];
  }
  for (size_t v = 0; v + 1 < first.size(); ++v)
    first[v + 1] += first[v];
  std::vector<int32_t> faces_round(static_cast<size_t>(first.back()));
  std::vector<int32_t> fill(first.begin(), first.end() - 1);
  for (size_t f = 0; f < tris.size(); ++f) {
    for (int32_t v : tris[f])
      faces_round[fill[v]++] = static_cast<int32_t>(f);
  }
  std::vector<bool> added(tris.size(), false);
  for (int32_t f : touched) {
    for (int i = 0; i < 3; ++i) {
      const int32_t a = tris[f][i], b = tris[f][(i + 1) % 3];
      for (int32_t j = first[a]; j < first[a + 1]; ++j) {
        const int32_t g = faces_round[j];
        const Tri& tg = tris[g];
        if (tg[0] != b && tg[1] != b && tg[2] != b) continue;  // not across edge ab
        if (in_touched[g] || added[g] || !remeshable(g)) continue;
        const auto t = in.tri(g);
        if (!in.finite(g) || orient2d(t[0], t[1], t[2]) <= 0) continue;
        added[g] = true;
        region.push_back(g);
      }
    }
  }
  return region;
}

// Retriangulate: the whole patch but its components' faces and the faces folded in u.
std::vector<int32_t> whole_region(const PatchInU& in, const std::vector<int32_t>& touched,
                                  const std::vector<int32_t>& inside,
                                  const std::vector<bool>& holds_component) {
  const size_t faces = in.patch.triangles.size();
  std::vector<int32_t> region = touched;
  std::vector<bool> in_region(faces, false);
  for (int32_t f : touched)
    in_region[f] = true;
  for (int32_t f : inside)
    in_region[f] = true;
  for (size_t f = 0; f < faces; ++f) {
    const auto fi = static_cast<int32_t>(f);
    if (in_region[f] || (!holds_component.empty() && holds_component[f])) continue;
    const auto t = in.tri(fi);
    if (!in.finite(fi) || orient2d(t[0], t[1], t[2]) <= 0) continue;
    in_region[f] = true;
    region.push_back(fi);
  }
  return region;
}

// Where rim segment k properly crosses constraint e (no endpoint on the other's line):
// the crossing's place along each and the point, in doubles.
struct Crossing {
  size_t rim_segment, edge;
  double along_rim, along_edge;
  Vec2 at;
};

std::vector<Crossing> proper_crossings(const std::vector<Vec2>& rim,
                                       const std::vector<std::pair<Vec2, Vec2>>& edges) {
  std::vector<Crossing> out;
  for (size_t k = 0; k < rim.size(); ++k) {
    const Vec2 &p = rim[k], &q = rim[(k + 1) % rim.size()];
    const auto [lo, hi] = bounds({p, q});
    for (size_t e = 0; e < edges.size(); ++e) {
      const auto& [a, b] = edges[e];
      if (std::max(a[0], b[0]) < lo[0] || std::min(a[0], b[0]) > hi[0] ||
          std::max(a[1], b[1]) < lo[1] || std::min(a[1], b[1]) > hi[1])
        continue;
      const double t = proper_crossing(p, q, a, b);
      if (t < 0) continue;
      const double s = proper_crossing(a, b, p, q);
      // All but through an endpoint: CGAL's exact split handles it (a rounded point
      // there would make a sliver edge).
      if (!(t > 1e-12 && t < 1 - 1e-12 && s > 1e-12 && s < 1 - 1e-12)) continue;
      out.push_back({k, e, t, s, {p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])}});
    }
  }
  return out;
}

// The constraints into the CDT - the patch's `edges` (as vertex pairs; `at` their
// handles), then ∂q closed - each split at its proper crossings, computed here in
// doubles and inserted as points of both. Left to the CDT, the crossings would be exact
// constructions whose every later predicate is degenerate by design (the point lies on
// both segments): the rational arithmetic that forces took 3.8 of 31 ms per window on
// the dense Sceaux mesh. A rounded crossing bends the two segments by a rounding error; every
// later step finds it on the rim within its tolerance, as it found the exact one.
// False when constraints that crossed each other otherwise made a vertex off the rim
// (only the rim may cross patch edges: the parameterization overlaps there).
bool insert_constraints(Cdt& cdt, const PatchInU& in,
                        const std::vector<std::pair<int32_t, int32_t>>& edges,
                        const std::map<int32_t, Cdt::Vertex_handle>& at,
                        const std::vector<Vec2>& rim) {
  std::vector<std::pair<Vec2, Vec2>> segments;
  for (const auto& [v, w] : edges)
    segments.push_back({in.u[v], in.u[w]});
  const std::vector<Crossing> crossings = proper_crossings(rim, segments);
  std::vector<Cdt::Vertex_handle> rim_handles;
  for (size_t k = 0; k < rim.size(); ++k) {
    Cdt::Vertex_handle h = cdt.insert(K::Point_2(rim[k][0], rim[k][1]));
    h->info().rim = static_cast<int32_t>(k);
    rim_handles.push_back(h);
  }
  std::vector<Cdt::Vertex_handle> crossing_handles;
  for (const Crossing& c : crossings)
    crossing_handles.push_back(cdt.insert(K::Point_2(c.at[0], c.at[1])));
  // Each segment as a chain through its crossings, in order along it.
  std::vector<std::vector<std::pair<double, size_t>>> on_edge(edges.size()), on_rim(rim.size());
  for (size_t i = 0; i < crossings.size(); ++i) {
    on_edge[crossings[i].edge].push_back({crossings[i].along_edge, i});
    on_rim[crossings[i].rim_segment].push_back({crossings[i].along_rim, i});
  }
  const auto chain = [&](Cdt::Vertex_handle from, Cdt::Vertex_handle to,
                         std::vector<std::pair<double, size_t>>& through) {
    std::sort(through.begin(), through.end());
    for (const auto& [t, i] : through) {
      cdt.insert_constraint(from, crossing_handles[i]);
      from = crossing_handles[i];
    }
    cdt.insert_constraint(from, to);
  };
  for (size_t e = 0; e < edges.size(); ++e)
    chain(at.at(edges[e].first), at.at(edges[e].second), on_edge[e]);
  for (size_t k = 0; k < rim.size(); ++k)
    chain(rim_handles[k], rim_handles[(k + 1) % rim.size()], on_rim[k]);
  for (Cdt::Finite_vertices_iterator v = cdt.finite_vertices_begin();
       v != cdt.finite_vertices_end(); ++v) {
    if (v->info().id == kNone && v->info().rim == kNone &&
        rim_parameter(rim, to_vec2(v->point())) < 0)
      return false;
  }
  return true;
}

// The CDT of `faces` with the rim inserted. Keeping edges, every edge of the faces is a
// constraint; re-triangulating, only the region's outline (shared with the faces that
// stay) is. False when patch edges cross (the parameterization overlaps there).
bool build_cdt(Cdt& cdt, const PatchInU& in, const std::vector<int32_t>& faces,
               const std::vector<Vec2>& rim, bool keep_edges) {
  const auto& tris = in.patch.triangles;
  cdt.clear();
  std::map<int32_t, Cdt::Vertex_handle> handle;
  std::map<std::pair<int32_t, int32_t>, int> uses;  // each edge once, in a fixed order
  for (int32_t f : faces) {
    for (int i = 0; i < 3; ++i) {
      const int32_t v = tris[f][i], w = tris[f][(i + 1) % 3];
      uses[{std::min(v, w), std::max(v, w)}]++;
      if (handle.count(v)) continue;
      Cdt::Vertex_handle h = cdt.insert(K::Point_2(in.u[v][0], in.u[v][1]));
      h->info().id = v;
      handle[v] = h;
    }
  }
  std::vector<std::pair<int32_t, int32_t>> edges;
  for (const auto& [vw, count] : uses) {
    if (keep_edges || count == 1) edges.push_back(vw);  // re-triangulating: the outline
  }
  return insert_constraints(cdt, in, edges, handle, rim);
}

// The region face holding a 2D point best (largest smallest barycentric coordinate).
struct RegionLocator {
  const PatchInU& in;
  const std::vector<int32_t>& region;
  Grid2 grid;  // by position in `region`, so ties keep region's order

  RegionLocator(const PatchInU& p, const std::vector<int32_t>& r) : in(p), region(r), grid(p.cell) {
    for (size_t i = 0; i < region.size(); ++i) {
      const auto t = in.tri(region[i]);
      const auto [lo, hi] = bounds({t[0], t[1], t[2]});
      grid.insert(static_cast<int32_t>(i), lo, hi);
    }
  }
  int32_t holder(const Vec2& p, std::array<double, 3>& bary) const {
    int32_t best = kNone;
    double best_min = -1e-7;
    // Within a hair of the point: a face holding it within the tolerance below.
    int32_t best_i = -1;
    grid.visit({p[0] - 1e-6, p[1] - 1e-6}, {p[0] + 1e-6, p[1] + 1e-6}, [&](int32_t i) {
      const int32_t f = region[i];
      const auto t = in.tri(f);
      const auto b = barycentric(p, t[0], t[1], t[2]);
      const double m = std::min({b[0], b[1], b[2]});
      // Ties go to the earlier face in `region`, whatever order the cells are visited in.
      if (m > best_min || (m == best_min && best_i >= 0 && i < best_i)) {
        best_min = m;
        best = f;
        best_i = i;
        bary = b;
      }
    });
    return best;
  }
};

// Re-triangulated, no refinement: the faces the Delaunay triangulation makes are the
// result, but for slivers of rounding-error area between nearly collinear outline points
// (where the outline bends in by a rounding error), which lie outside the region.
void mark_free_strip(Cdt& cdt, const StripTest& in_strip) {
  for (Cdt::Finite_faces_iterator f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    std::array<Vec2, 3> p{};
    for (int i = 0; i < 3; ++i)
      p[i] = to_vec2(f->vertex(i)->point());
    double longest = 0;
    for (int i = 0; i < 3; ++i)
      longest =
          std::max(longest, std::hypot(p[(i + 1) % 3][0] - p[i][0], p[(i + 1) % 3][1] - p[i][1]));
    f->set_in_domain(std::abs(orient2d(p[0], p[1], p[2])) > 1e-12 * longest * longest &&
                     in_strip(f));
  }
}

// Strip vertices: every CDT vertex, with its 3D position (barycentric in the face that
// holds it), and the rim's vertices in ∂q order with the faces they lie in. Points a
// rounding error apart on the rim are one point: `same_as` maps the dropped one to it.
std::map<Cdt::Vertex_handle, int32_t> strip_vertices(const Cdt& cdt, const RegionLocator& where,
                                                     const CutRim& cut, Embedding& e,
                                                     std::vector<int32_t>& same_as) {
  const PatchGeometry& patch = where.in.patch;
  std::map<Cdt::Vertex_handle, int32_t> strip_id;
  std::vector<std::pair<double, int32_t>> on_rim;
  std::vector<int32_t> on_rim_face;
  for (Cdt::Finite_vertices_iterator v = cdt.finite_vertices_begin();
       v != cdt.finite_vertices_end(); ++v) {
    const Vec2 p = to_vec2(v->point());
    const double at = v->info().rim >= 0  ? static_cast<double>(v->info().rim)
                      : v->info().steiner ? -1.0
                                          : rim_parameter(cut.points, p);
    const double param = at < 0 ? -1.0 : cut.original_place(at);
    Vec3 pos;
    std::array<double, 3> b{};
    const int32_t face = where.holder(p, b);
    if (v->info().id >= 0) {
      pos = patch.positions[v->info().id];
    } else {
      if (face == kNone) {
        e.problem = {Failure::RimLeavesThePatch, "a rim point falls outside the patch"};
        return {};
      }
      const Tri& t = patch.triangles[face];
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
      on_rim_face.push_back(face);
    }
  }
  std::vector<std::pair<double, std::pair<int32_t, int32_t>>> order;
  for (size_t i = 0; i < on_rim.size(); ++i)
    order.push_back({on_rim[i].first, {on_rim[i].second, on_rim_face[i]}});
  std::sort(order.begin(), order.end());
  // Keep the first of points a rounding error apart (a rim vertex sitting on a patch
  // edge, and that edge's intersection with the rim), preferring an original vertex.
  // Params wrap around: n is param 0 again.
  const double n_rim = static_cast<double>(cut.n);
  same_as.resize(e.positions.size());
  for (size_t i = 0; i < same_as.size(); ++i)
    same_as[i] = static_cast<int32_t>(i);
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
  e.rim_vertex_place = cut.vertex_place;
  e.rim_vertex_entry.assign(cut.n, kNone);
  for (size_t k = 0, i = 0; k < cut.n; ++k) {
    // Within the merge's tolerance: where a patch edge passes through a rim vertex, the
    // point kept for both may carry the crossing's rounded place.
    while (i < e.rim_param.size() && e.rim_param[i] < cut.vertex_place[k] - 1e-9)
      ++i;
    if (i < e.rim_param.size() && std::abs(e.rim_param[i] - cut.vertex_place[k]) < 1e-9)
      e.rim_vertex_entry[k] = static_cast<int32_t>(i);
  }
  return strip_id;
}

// Strip triangles: inside a region face and outside ∂q, with texture coordinates
// interpolated in the original face under each corner.
void strip_triangles(const Cdt& cdt, const RegionLocator& where,
                     const std::vector<std::array<Vec2, 3>>& face_uv,
                     const std::map<Cdt::Vertex_handle, int32_t>& strip_id,
                     const std::vector<int32_t>& same_as, bool keep_edges, Embedding& e) {
  const auto& tris = where.in.patch.triangles;
  for (Cdt::Finite_faces_iterator f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    Vec2 c{0, 0};
    for (int i = 0; i < 3; ++i) {
      const Vec2 q = to_vec2(f->vertex(i)->point());
      c[0] += q[0] / 3;
      c[1] += q[1] / 3;
    }
    std::array<double, 3> b{};
    const int32_t face = where.holder(c, b);
    if (face == kNone) continue;
    Tri t{};
    std::array<Vec2, 3> uv{};
    const auto orig = where.in.tri(face);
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
        if (const int32_t g = where.holder(q, bq); g != kNone) {
          src = g;
          corner_tri = where.in.tri(g);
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
}

// The median length of the patch's edges in u (each face's three, finite ones only);
// infinity for a patch without any.
double median_edge_in_u(const PatchGeometry& patch, const std::vector<Vec2>& u) {
  std::vector<double> lengths;
  for (const Tri& t : patch.triangles) {
    for (int i = 0; i < 3; ++i) {
      const Vec2 &a = u[t[i]], &b = u[t[(i + 1) % 3]];
      const double l = std::hypot(a[0] - b[0], a[1] - b[1]);
      if (std::isfinite(l)) lengths.push_back(l);
    }
  }
  return upper_median(lengths, std::numeric_limits<double>::infinity());
}

}  // namespace

// Step 5 and step 7, in order: the rim's collapse onto nearby patch vertices, the faces
// it touches, the strip's region, the CDT with the rim cut in, the refinement, and the
// strip read back out with its 3D positions and texture coordinates.
Embedding embed_rim(const PatchGeometry& patch, const std::vector<Vec2>& u,
                    const std::vector<std::array<Vec2, 3>>& face_uv,
                    const std::vector<Vec2>& rim_in, const std::function<bool(int32_t)>& remeshable,
                    size_t max_added_faces, EmbedMode mode,
                    const std::vector<bool>& holds_component, const std::vector<bool>& corners) {
  Embedding e;
  // A hair is 0.2 of the rim's mean edge, or of the patch's median edge in u where the
  // mesh is finer (a dense photogrammetric wall: snapped or threaded a rim's hair of 3 cm
  // from its course, the component's rim would zig-zag through the strip). The rim moves
  // by less than that; the original surface not at all.
  const double hair = 0.2 * std::min(mean_edge(rim_in), median_edge_in_u(patch, u));
  const PatchInU in(patch, u, std::max(mean_edge(rim_in), 1e-9));
  std::vector<bool> on_rim(patch.positions.size(), false);
  std::vector<Vec2> moved = snap_rim_vertices(in, rim_in, hair, on_rim);
  snap_corners_to_creases(in, corners, hair, moved);
  std::vector<double> place = slide_rim_vertices(in, rim_in, hair, corners, moved);
  CutRim cut = thread_onto_rim(in, moved, std::move(place), hair, on_rim);
  resample_to_local_edges(in, cut);
  const std::vector<Vec2>& rim = cut.points;

  const std::vector<int32_t> touched = touched_faces(in, rim, e);
  if (e.problem) return e;
  e.touched_faces = touched;
  const bool keep_edges = mode == EmbedMode::KeepOriginalEdges;
  std::vector<int32_t> region = keep_edges
                                    ? grow_region(in, touched, e.inside_faces, remeshable)
                                    : whole_region(in, touched, e.inside_faces, holds_component);
  Cdt cdt;
  if (!build_cdt(cdt, in, region, rim, keep_edges)) {
    if (!keep_edges) {
      e.problem = {Failure::ParameterizationOverlaps,
                   "the patch's outline crosses itself in u (the parameterization overlaps)"};
      return e;
    }
    region = touched;  // a neighbour overlaps in u: remesh the touched faces alone
    if (!build_cdt(cdt, in, region, rim, keep_edges)) {
      e.problem = {
          Failure::ParameterizationOverlaps,
          "patch edges cross each other under the component (the parameterization overlaps)"};
      return e;
    }
  }
  const RegionLocator where(in, region);
  // A CDT triangle is in the strip when its centroid lies in a region face and outside
  // ∂q, and the midpoints of its edges that are no constraint lie in region faces too.
  // A triangle of the CDT's hull along a straight stretch of the region's outline (the
  // patch's vertices there are collinear, or all but) has its centroid a rounding error
  // from a region face, and such an edge outside the region. (Free triangulation: one
  // may span several original faces, which the midpoints also catch where the region's
  // vertices are cocircular.) A constrained edge is a patch edge or the rim's: in the
  // region's closure.
  auto in_strip = [&](const Cdt::Face_handle& f) {
    std::array<Vec2, 3> p{};
    for (int i = 0; i < 3; ++i)
      p[i] = to_vec2(f->vertex(i)->point());
    const Vec2 c{(p[0][0] + p[1][0] + p[2][0]) / 3, (p[0][1] + p[1][1] + p[2][1]) / 3};
    std::array<double, 3> b{};
    const int32_t face = where.holder(c, b);
    if (face == kNone || std::min({b[0], b[1], b[2]}) < 0 || ring_contains(rim, c)) return false;
    for (int i = 0; i < 3; ++i) {
      if (f->is_constrained(i)) continue;  // the edge opposite vertex i
      const Vec2 &a = p[Cdt::cw(i)], &q = p[Cdt::ccw(i)];
      if (where.holder({(a[0] + q[0]) / 2, (a[1] + q[1]) / 2}, b) == kNone) return false;
    }
    return true;
  };
  if (keep_edges) {
    refine_strip(cdt, rim, region_outline(patch.triangles, u, region), 0.5 * mean_edge(rim),
                 region.size(), max_added_faces, in_strip);
  } else {
    mark_free_strip(cdt, in_strip);
  }
  std::vector<int32_t> same_as;
  const auto strip_id = strip_vertices(cdt, where, cut, e, same_as);
  if (e.problem) return e;
  strip_triangles(cdt, where, face_uv, strip_id, same_as, keep_edges, e);
  e.replaced_faces = region;
  return e;
}

}  // namespace semanticmesh::fusion::detail
