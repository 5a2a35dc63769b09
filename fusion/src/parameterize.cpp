#include "semanticmesh/fusion/parameterize.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <queue>
#include <utility>

#include "semanticmesh/core/vec_math.hpp"

namespace semanticmesh::fusion {
namespace {

bool is_zero(const Vec3& a) {
  return a[0] == 0 && a[1] == 0 && a[2] == 0;
}

// a with its component along the unit vector n removed.
Vec3 reject(const Vec3& a, const Vec3& n) {
  return sub(a, scale(n, dot(a, n)));
}

// Some unit vector perpendicular to the unit vector n: the world axis least aligned with
// n, made perpendicular (always well conditioned).
Vec3 any_perpendicular(const Vec3& n) {
  const double ax = std::abs(n[0]), ay = std::abs(n[1]), az = std::abs(n[2]);
  const Vec3 axis = ax <= ay && ax <= az ? Vec3{1, 0, 0} : ay <= az ? Vec3{0, 1, 0} : Vec3{0, 0, 1};
  const Vec3 t = reject(axis, n);
  return scale(t, 1.0 / norm(t));
}

// The minimal rotation turning the unit vector `from` into the unit vector `to`, applied
// to v (Rodrigues with the unnormalised axis k = from × to). For opposite normals the
// minimal rotation is not unique: turn by π about `hinge` (the edge, made perpendicular
// to `from`), i.e. fold over the edge.
Vec3 rotate_minimal(const Vec3& from, const Vec3& to, const Vec3& v, const Vec3& hinge) {
  const double c = dot(from, to);
  if (1.0 + c < 1e-12) {
    Vec3 u = reject(hinge, from);
    const double len = norm(u);
    u = len > 0 ? scale(u, 1.0 / len) : any_perpendicular(from);
    return sub(scale(u, 2.0 * dot(u, v)), v);
  }
  const Vec3 k = cross(from, to);
  return add(add(scale(v, c), cross(k, v)), scale(k, dot(k, v) / (1.0 + c)));
}

// Angle wrapped to (-π, π].
double wrap_angle(double a) {
  constexpr double pi = std::numbers::pi;
  a = std::remainder(a, 2.0 * pi);
  return a <= -pi ? a + 2.0 * pi : a;
}

// One vertex's tangent frame F: unit normal n, tangent axes t and b = n × t.
struct Frame {
  Vec3 n{0, 0, 0};
  Vec3 t{0, 0, 0};
  Vec3 b{0, 0, 0};
};

Frame make_frame(const Vec3& n, const Vec3& t) {
  return {n, t, cross(n, t)};
}

// Neighbour lists in one flat array (CSR): neighbours of v are adj[first[v] .. first[v+1]).
struct Adjacency {
  std::vector<int32_t> first;
  std::vector<int32_t> adj;
};

bool valid_triangle(const Tri& t, size_t n) {
  for (const int32_t v : t) {
    if (v < 0 || static_cast<size_t>(v) >= n) return false;
  }
  return true;
}

// Bucketed by vertex (a counting sort), then each vertex's few neighbours sorted and
// deduplicated: the same lists as sorting all edge pairs, which was a quarter of the
// parameterization's instructions on a dense patch of 10^4 faces (61 of 229 M on the
// dense Sceaux windows).
Adjacency build_adjacency(const PatchGeometry& patch) {
  const size_t n = patch.positions.size();
  Adjacency g;
  g.first.assign(n + 1, 0);
  auto for_each_edge = [&](auto&& visit) {
    for (const Tri& t : patch.triangles) {
      if (!valid_triangle(t, n)) continue;
      for (int c = 0; c < 3; ++c) {
        const int32_t a = t[c], b = t[(c + 1) % 3];
        if (a == b) continue;
        visit(a, b);
        visit(b, a);
      }
    }
  };
  for_each_edge([&](int32_t a, int32_t) { ++g.first[a + 1]; });
  for (size_t v = 0; v < n; ++v)
    g.first[v + 1] += g.first[v];
  std::vector<int32_t> all(static_cast<size_t>(g.first[n]));
  std::vector<int32_t> fill(g.first.begin(), g.first.end() - 1);
  for_each_edge([&](int32_t a, int32_t b) { all[fill[a]++] = b; });
  g.adj.reserve(all.size() / 2);
  for (size_t v = 0; v < n; ++v) {
    const auto begin = all.begin() + g.first[v], end = all.begin() + g.first[v + 1];
    std::sort(begin, end);
    g.first[v] = static_cast<int32_t>(g.adj.size());
    g.adj.insert(g.adj.end(), begin, std::unique(begin, end));
  }
  g.first[n] = static_cast<int32_t>(g.adj.size());
  return g;
}

// The seed's normal: its vertex normal, else the patch's total area vector, else any
// direction perpendicular to x_axis (a flat or degenerate seed still gets a frame).
Vec3 seed_normal(const PatchGeometry& patch, const std::vector<Vec3>& normals) {
  const Vec3& n = normals[patch.seed];
  if (!is_zero(n)) return n;
  Vec3 sum{0, 0, 0};
  for (const Tri& t : patch.triangles) {
    if (!valid_triangle(t, patch.positions.size())) continue;
    const Vec3& p0 = patch.positions[t[0]];
    sum = add(sum, cross(sub(patch.positions[t[1]], p0), sub(patch.positions[t[2]], p0)));
  }
  const double len = norm(sum);
  if (len > 0) return scale(sum, 1.0 / len);
  const double xl = norm(patch.x_axis);
  return xl > 0 ? any_perpendicular(scale(patch.x_axis, 1.0 / xl)) : Vec3{0, 0, 1};
}

// F_1: x_axis projected on the seed's tangent plane; if it is (nearly) along the normal,
// any tangent direction, so the result is still a frame.
Frame seed_frame(const PatchGeometry& patch, const Vec3& n) {
  const Vec3 x = reject(patch.x_axis, n);
  const double len = norm(x);
  if (len > 1e-12 * norm(patch.x_axis)) return make_frame(n, scale(x, 1.0 / len));
  return make_frame(n, any_perpendicular(n));
}

// One candidate of eq. 4 for vertex k through its upper neighbour i.
struct Candidate {
  Vec2 u;        // v_{1,i} + R_{1,i} v_{i,k}, in F_1
  double angle;  // R_{1,k} = R_{1,i} R_{i,k} as a rotation angle between tangent axes
  double weight;
};

// The candidate for vertex k (at pk, frame fk) through its upper neighbour i (at pi,
// frame fi, already at ui turned by theta_i); its weight is still alpha beta of eq. 5.
Candidate candidate_through(const Vec3& pi, const Frame& fi, const Vec2& ui, double theta_i,
                            const Vec3& pk, const Frame& fk, const ParameterizeOptions& options) {
  const Vec3 e = sub(pk, pi);
  const Vec3 proj = reject(e, fi.n);
  const double plen = norm(proj);
  // An edge along the normal has no tangent direction: it contributes nothing.
  const double stretch = plen > 0 ? std::min(norm(e) / plen, options.max_stretch) : 0.0;
  const Vec3 v3 = scale(proj, stretch);
  const double vx = dot(v3, fi.t), vy = dot(v3, fi.b);
  const double c = std::cos(theta_i), s = std::sin(theta_i);
  const Vec2 cand{ui[0] + c * vx - s * vy, ui[1] + s * vx + c * vy};
  const Vec3 tk = rotate_minimal(fk.n, fi.n, fk.t, e);
  const double rho = std::atan2(dot(tk, fi.b), dot(tk, fi.t));
  const double alpha = std::hypot(cand[0], cand[1]);
  const double beta = 1.0 + options.curvature_weight * (1.0 - dot(fi.n, fk.n));
  return {cand, theta_i + rho, alpha * beta};  // weight: its inverse, in blend
}

// A vertex's place in F_1 and the angle of its R_{1,k}.
struct Placed {
  Vec2 u;
  double theta;
};

// Eq. 4 and the blend of R_{1,k}: the candidates weighted by their inverse alpha beta,
// normalised (their weights are overwritten so).
Placed blend(std::vector<Candidate>& cands) {
  // Candidates at the seed itself (alpha = 0) would take all the weight; a floor far
  // below any real length keeps the weights finite and equal if all are at the seed.
  double max_ab = 0.0;
  for (const Candidate& c : cands)
    max_ab = std::max(max_ab, c.weight);
  const double floor_ab = max_ab > 0 ? 1e-12 * max_ab : 1.0;
  double sum = 0.0;
  size_t best = 0;
  for (size_t j = 0; j < cands.size(); ++j) {
    cands[j].weight = 1.0 / std::max(cands[j].weight, floor_ab);
    sum += cands[j].weight;
    if (cands[j].weight > cands[best].weight) best = j;
  }
  Vec2 uk{0, 0};
  double turn = 0.0;
  for (const Candidate& c : cands) {
    const double w = c.weight / sum;
    uk[0] += w * c.u[0];
    uk[1] += w * c.u[1];
    turn += w * wrap_angle(c.angle - cands[best].angle);
  }
  return {uk, cands[best].angle + turn};
}

}  // namespace

std::vector<Vec3> vertex_normals(const PatchGeometry& patch) {
  const size_t n = patch.positions.size();
  std::vector<Vec3> normals(n, Vec3{0, 0, 0});
  for (const Tri& t : patch.triangles) {
    if (!valid_triangle(t, n)) continue;
    const Vec3& p0 = patch.positions[t[0]];
    // The cross product is twice the area times the unit normal: area weighting for free.
    const Vec3 c = cross(sub(patch.positions[t[1]], p0), sub(patch.positions[t[2]], p0));
    for (const int32_t v : t)
      normals[v] = add(normals[v], c);
  }
  for (Vec3& v : normals) {
    const double len = norm(v);
    v = len > 0 ? scale(v, 1.0 / len) : Vec3{0, 0, 0};
  }
  return normals;
}

// Frames are represented by their tangent axes, so a rotation between two frames is one
// angle: R_{a,b} = the minimal rotation turning n_b into n_a, applied to t_b, measured
// against (t_a, b_a). The accumulated R_{1,k} is then the angle theta[k], and a vector
// with F_k coordinates c has F_1 coordinates rot(theta[k]) c. v_{a,b} is the edge a -> b
// projected on a's tangent plane and rescaled to the edge's 3D length, in F_a (so noise
// along the normal lengthens the map by ~sigma^2 relative, whatever the paths).
//
// Eq. 5 as read here. The paper writes w_i = (alpha_i / sum alpha_j)^-1 (beta_i /
// sum beta_j)^-1 with alpha_i = |v_{1,i} + R_{1,i} v_{i,k}|, but its extracted beta_i =
// n_i . n_k + 1 would grow where the normals agree, giving turning normals more weight,
// against the stated intent ("the greater the curvature change, the smaller the weight").
// We take beta_i = 1 + curvature_weight (1 - n_i . n_k), a penalty in [1, 1 + 2 c]. The
// sums in the paper's denominators are common to all i and cancel once the weights are
// normalised to sum 1, so w_i = (1 / (alpha_i beta_i)) / sum_j (1 / (alpha_j beta_j)).
//
// R_{1,k}: the weighted blend of the candidates R_{1,i} R_{i,k}, with the same w_i. All
// of them turn n_k into n_1, so they differ only by a turn about the normal: the blend is
// the weighted mean of their angles (unwrapped around the best-weighted one), an exact
// rotation with no re-orthonormalisation. Blending rather than taking the best neighbour
// averages the transport's noise (holonomy of noisy normals) the way eq. 4 averages the
// vectors, where the best neighbour alone would make it a single-path chain again
// (measured on noisy planes: ~15% less error). ShortestPath has one candidate: eq. 3.
std::vector<Vec2> parameterize_geodesic_vectors(const PatchGeometry& patch,
                                                const ParameterizeOptions& options) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  const size_t n = patch.positions.size();
  std::vector<Vec2> u(n, Vec2{nan, nan});
  if (patch.seed < 0 || static_cast<size_t>(patch.seed) >= n) return u;

  const Adjacency g = build_adjacency(patch);
  const std::vector<Vec3> normals =
      patch.normals.size() == n ? patch.normals : vertex_normals(patch);
  const auto& p = patch.positions;
  const bool multi = options.paths == ParameterizeOptions::Paths::MultiPath;

  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<int32_t> pred(n, kNone);
  std::vector<char> done(n, 0);
  std::vector<Frame> frame(n);
  std::vector<double> theta(n, 0.0);

  // Finalises vertex k (its upper neighbours are exactly the `done` ones): eq. 3 through
  // the Dijkstra predecessor, or eq. 4 over all upper neighbours.
  std::vector<Candidate> cands;
  auto finalize = [&](int32_t k) {
    // A vertex without a normal (only degenerate faces) borrows its predecessor's.
    const Vec3 nk = is_zero(normals[k]) ? frame[pred[k]].n : normals[k];
    frame[k] = make_frame(nk, any_perpendicular(nk));
    const Frame& fk = frame[k];
    cands.clear();
    auto consider = [&](int32_t i) {
      cands.push_back(candidate_through(p[i], frame[i], u[i], theta[i], p[k], fk, options));
    };
    if (multi) {
      for (int32_t a = g.first[k]; a < g.first[k + 1]; ++a) {
        if (done[g.adj[a]]) consider(g.adj[a]);
      }
    } else {
      consider(pred[k]);
    }
    const Placed placed = blend(cands);
    u[k] = placed.u;
    theta[k] = placed.theta;
  };

  // Dijkstra over edge lengths with a binary heap (lazy deletion): the visiting order of
  // eq. 4 and, for ShortestPath, the paths of eq. 3.
  using Entry = std::pair<double, int32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  const int32_t s = patch.seed;
  dist[s] = 0.0;
  heap.emplace(0.0, s);
  while (!heap.empty()) {
    const auto [d, k] = heap.top();
    heap.pop();
    if (done[k] || d > dist[k]) continue;
    if (k == s) {
      const Vec3 ns = is_zero(patch.seed_normal) ? seed_normal(patch, normals) : patch.seed_normal;
      frame[k] = seed_frame(patch, ns);
      u[k] = {0.0, 0.0};
      theta[k] = 0.0;
    } else {
      finalize(k);
    }
    done[k] = 1;
    for (int32_t a = g.first[k]; a < g.first[k + 1]; ++a) {
      const int32_t j = g.adj[a];
      if (done[j]) continue;
      const double dj = d + norm(sub(p[j], p[k]));
      if (dj < dist[j]) {
        dist[j] = dj;
        pred[j] = k;
        heap.emplace(dj, j);
      }
    }
  }
  return u;
}

}  // namespace semanticmesh::fusion
