#include "semanticmesh/fusion/deform.hpp"

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <numbers>
#include <string>
#include <string_view>

namespace semanticmesh::fusion {
namespace {

using Mat3d = Eigen::Matrix3d;
using SparseMat = Eigen::SparseMatrix<double>;

// Clamped cotangent weights: w_ij = clamp(½(cot α + cot β), kWeightFloor, kWeightCeiling).
// Boxy components have right angles (cot 0: the diagonal of every split quad) and obtuse
// slivers (negative sums). A strictly positive weight on every edge makes L a weighted
// graph Laplacian, so the Dirichlet block is an irreducibly diagonally dominant M-matrix:
// SPD whenever every interior vertex reaches the rim, and harmonic interpolation of the
// frames obeys the maximum principle (no overshoot). Where triangles are well shaped
// the weights are the cotangent ones, which keep the shape better than uniform weights.
constexpr double kWeightFloor = 0.05;
// Caps needles (an angle below ~0.06°) so one sliver cannot swamp the matrix's conditioning.
constexpr double kWeightCeiling = 1e3;

struct Edge {
  int32_t lo, hi;
  double weight;
};

// Joins pieces into one message (a literal + std::string trips a false -Wrestrict in GCC 12).
Result<DeformResult> fail(std::initializer_list<std::string_view> pieces) {
  std::string message;
  for (std::string_view p : pieces)
    message.append(p);
  return make_error<DeformResult>("", 0, std::move(message));
}

bool finite(const Vec3& p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

Eigen::Vector3d to_eigen(const Vec3& p) {
  return {p[0], p[1], p[2]};
}

Mat3d to_eigen(const Mat3& m) {
  Mat3d r;
  r << m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8];
  return r;
}

Mat3 from_eigen(const Mat3d& m) {
  return {m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1), m(2, 2)};
}

// U·diag(1, 1, ±1)·Vᵀ from the SVD M = U·S·Vᵀ: the rotation nearest to M (polar factor)
// with the sign fixed so that a reflection never comes out.
Mat3d nearest_rotation(const Mat3d& m) {
  const Eigen::JacobiSVD<Mat3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3d fix = Mat3d::Identity();
  fix(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * fix * svd.matrixV().transpose();
}

double rotation_angle_deg(const Mat3d& r) {
  const double c = std::clamp((r.trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c) * 180.0 / std::numbers::pi;
}

// Edges with their clamped cotangent weights, each once (lo < hi), sorted.
std::vector<Edge> cotangent_edges(const std::vector<Vec3>& rest, const std::vector<Tri>& tris) {
  std::vector<Edge> half;  // one entry per triangle corner: the cotangent of that corner
  half.reserve(tris.size() * 3);
  for (const Tri& t : tris) {
    for (int k = 0; k < 3; ++k) {
      const int32_t a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3];
      const Eigen::Vector3d u = to_eigen(rest[a]) - to_eigen(rest[c]);
      const Eigen::Vector3d v = to_eigen(rest[b]) - to_eigen(rest[c]);
      const double cross = u.cross(v).norm();
      // A zero-area triangle has no angle to speak of: its edges still get the floor.
      const double cot = cross > 0 ? std::min(u.dot(v) / cross, kWeightCeiling) : 0.0;
      half.push_back({std::min(a, b), std::max(a, b), cot});
    }
  }
  std::sort(half.begin(), half.end(),
            [](const Edge& x, const Edge& y) { return x.lo != y.lo ? x.lo < y.lo : x.hi < y.hi; });
  std::vector<Edge> edges;
  for (size_t i = 0; i < half.size();) {
    Edge e{half[i].lo, half[i].hi, 0.0};
    for (; i < half.size() && half[i].lo == e.lo && half[i].hi == e.hi; ++i)
      e.weight += half[i].weight;
    e.weight = std::clamp(0.5 * e.weight, kWeightFloor, kWeightCeiling);
    edges.push_back(e);
  }
  return edges;
}

// Vertices that no path of edges joins to a rim vertex (breadth-first from the rim).
std::vector<int32_t> unreached_vertices(size_t n, const std::vector<Edge>& edges,
                                        const std::vector<int32_t>& rim) {
  std::vector<std::vector<int32_t>> adjacent(n);
  for (const Edge& e : edges) {
    adjacent[e.lo].push_back(e.hi);
    adjacent[e.hi].push_back(e.lo);
  }
  std::vector<bool> seen(n, false);
  std::vector<int32_t> queue(rim.begin(), rim.end());
  for (int32_t r : rim)
    seen[r] = true;
  for (size_t head = 0; head < queue.size(); ++head) {
    for (int32_t w : adjacent[queue[head]]) {
      if (!seen[w]) {
        seen[w] = true;
        queue.push_back(w);
      }
    }
  }
  std::vector<int32_t> unreached;
  for (size_t v = 0; v < n; ++v)
    if (!seen[v]) unreached.push_back(static_cast<int32_t>(v));
  return unreached;
}

// The Dirichlet block of L: rows for the interior vertices, the rim's values known.
struct System {
  std::vector<int32_t> row;       // vertex -> row of L_II; kNone on the rim
  std::vector<int32_t> rim_slot;  // vertex -> its index in DeformInput::rim; kNone inside
  int32_t m = 0;                  // interior vertices
  SparseMat l;                    // L_II
};

System build_system(const DeformInput& in, const std::vector<Edge>& edges) {
  System s;
  const size_t n = in.rest.size();
  s.row.assign(n, 0);
  s.rim_slot.assign(n, kNone);
  for (size_t k = 0; k < in.rim.size(); ++k) {
    s.row[in.rim[k]] = kNone;
    s.rim_slot[in.rim[k]] = static_cast<int32_t>(k);
  }
  for (int32_t& r : s.row)
    if (r != kNone) r = s.m++;
  std::vector<Eigen::Triplet<double>> entries;
  std::vector<double> diagonal(s.m, 0.0);
  for (const Edge& e : edges) {
    const int32_t a = s.row[e.lo], b = s.row[e.hi];
    // Every edge counts on the diagonal, rim neighbours included: their terms move right.
    if (a != kNone) diagonal[a] += e.weight;
    if (b != kNone) diagonal[b] += e.weight;
    if (a != kNone && b != kNone) {
      entries.emplace_back(a, b, -e.weight);
      entries.emplace_back(b, a, -e.weight);
    }
  }
  for (int32_t r = 0; r < s.m; ++r)
    entries.emplace_back(r, r, diagonal[r]);
  s.l.resize(s.m, s.m);
  s.l.setFromTriplets(entries.begin(), entries.end());
  return s;
}

// -L_IB · values: what the rim's known values (one N-vector per rim slot) give each row.
template <size_t N>
Eigen::MatrixXd rim_terms(const System& s, const std::vector<Edge>& edges,
                          const std::vector<std::array<double, N>>& values) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(s.m, static_cast<Eigen::Index>(N));
  for (const Edge& e : edges) {
    for (const auto& [inside, rim] : {std::pair{e.lo, e.hi}, std::pair{e.hi, e.lo}}) {
      if (s.row[inside] == kNone || s.row[rim] != kNone) continue;
      const std::array<double, N>& value = values[s.rim_slot[rim]];
      for (size_t c = 0; c < N; ++c)
        out(s.row[inside], c) += e.weight * value[c];
    }
  }
  return out;
}

// Eq. 6 on the one-ring: δ̃_i = Σ_j w_ij R_ij (p_i − p_j), each edge vector of δ_i rotated
// by its edge's frame (the rotation nearest the mean of its ends' frames). With one frame
// for all this is exactly R·δ_i. Rotating δ_i whole by R_i instead loses the curvature a
// varying frame field implies: flat parts keep δ = 0 while the rotated folds pull the
// interior inwards (a rim bent onto r = 5 sank the recess by 0.03, five times more).
Eigen::MatrixXd rotated_laplacian(const DeformInput& in, const System& s,
                                  const std::vector<Edge>& edges,
                                  const std::vector<Mat3d>& frames) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(s.m, 3);
  for (const Edge& e : edges) {
    const int32_t a = s.row[e.lo], b = s.row[e.hi];
    if (a == kNone && b == kNone) continue;
    const Mat3d r = frames.size() == 1 ? frames[0] : nearest_rotation(frames[e.lo] + frames[e.hi]);
    const Eigen::RowVector3d d =
        e.weight * (r * (to_eigen(in.rest[e.lo]) - to_eigen(in.rest[e.hi]))).transpose();
    if (a != kNone) out.row(a) += d;
    if (b != kNone) out.row(b) -= d;
  }
  return out;
}

// Best-fit rotation (Kabsch, equal weights) of the centred rest rim onto the centred
// targets; false when the rim is too degenerate (collinear) to fix a rotation.
bool best_fit_rotation(const std::vector<Vec3>& rest, const std::vector<int32_t>& rim,
                       const std::vector<Vec3>& target, Mat3d& rotation) {
  Eigen::Vector3d rest_mean = Eigen::Vector3d::Zero(), target_mean = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < rim.size(); ++k) {
    rest_mean += to_eigen(rest[rim[k]]);
    target_mean += to_eigen(target[k]);
  }
  rest_mean /= static_cast<double>(rim.size());
  target_mean /= static_cast<double>(rim.size());
  Mat3d h = Mat3d::Zero();
  for (size_t k = 0; k < rim.size(); ++k)
    h += (to_eigen(rest[rim[k]]) - rest_mean) * (to_eigen(target[k]) - target_mean).transpose();
  const Eigen::JacobiSVD<Mat3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d s = svd.singularValues();
  if (!(s(1) > 1e-12 * s(0))) return false;
  // h = U S Vᵀ maps rest onto target by V·Uᵀ; flip the weakest axis if that reflects.
  Mat3d fix = Mat3d::Identity();
  fix(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  rotation = svd.matrixV() * fix * svd.matrixU().transpose();
  return true;
}

bool is_rotation(const Mat3d& r) {
  return r.allFinite() && (r.transpose() * r - Mat3d::Identity()).norm() < 1e-6 &&
         r.determinant() > 0;
}

// Checks sizes, ids and finiteness; an empty string when the input is usable.
std::string check_input(const DeformInput& in) {
  const size_t n = in.rest.size();
  auto in_range = [n](int32_t v) { return v >= 0 && static_cast<size_t>(v) < n; };
  if (n == 0 || in.triangles.empty()) return "empty component (no vertices or no triangles)";
  if (in.rim.size() < 3) return "the rim has fewer than 3 vertices";
  if (in.rim_target.size() != in.rim.size()) {
    return std::string("rim_target has ") + std::to_string(in.rim_target.size()) +
           " positions for " + std::to_string(in.rim.size()) + " rim vertices";
  }
  if (!in.rim_rotation.empty() && in.rim_rotation.size() != in.rim.size()) {
    return std::string("rim_rotation has ") + std::to_string(in.rim_rotation.size()) +
           " frames for " + std::to_string(in.rim.size()) + " rim vertices (give none or all)";
  }
  for (size_t v = 0; v < n; ++v) {
    if (!finite(in.rest[v]))
      return std::string("rest position of vertex ") + std::to_string(v) + " is not finite";
  }
  for (size_t f = 0; f < in.triangles.size(); ++f) {
    const Tri& t = in.triangles[f];
    if (!in_range(t[0]) || !in_range(t[1]) || !in_range(t[2]))
      return std::string("triangle ") + std::to_string(f) + " has a vertex id out of range";
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      return std::string("triangle ") + std::to_string(f) + " repeats a vertex";
  }
  std::vector<bool> on_rim(n, false);
  for (size_t k = 0; k < in.rim.size(); ++k) {
    const int32_t v = in.rim[k];
    if (!in_range(v)) {
      return std::string("rim vertex ") + std::to_string(k) + " has id " + std::to_string(v) +
             ", out of range for " + std::to_string(n) + " vertices";
    }
    if (on_rim[v]) return std::string("vertex ") + std::to_string(v) + " appears twice on the rim";
    on_rim[v] = true;
    if (!finite(in.rim_target[k]))
      return std::string("rim target ") + std::to_string(k) + " is not finite";
    if (!in.rim_rotation.empty() && !is_rotation(to_eigen(in.rim_rotation[k])))
      return std::string("rim_rotation ") + std::to_string(k) + " is not a rotation matrix";
  }
  return {};
}

}  // namespace

Result<DeformResult> deform_component(const DeformInput& input) {
  if (std::string problem = check_input(input); !problem.empty()) return fail({problem});
  const size_t n = input.rest.size();
  const std::vector<Edge> edges = cotangent_edges(input.rest, input.triangles);
  if (const std::vector<int32_t> lost = unreached_vertices(n, edges, input.rim); !lost.empty()) {
    return fail({std::to_string(lost.size()), " vertices (the first is ", std::to_string(lost[0]),
                 ") are not connected to the rim by edges: their position is undetermined"});
  }

  const System system = build_system(input, edges);
  const int32_t m = system.m;

  DeformResult result;
  result.positions.assign(n, Vec3{0, 0, 0});
  for (size_t k = 0; k < input.rim.size(); ++k)
    result.positions[input.rim[k]] = input.rim_target[k];

  Eigen::SimplicialLDLT<SparseMat> solver;
  if (m > 0) {
    solver.compute(system.l);
    // LDLᵀ also factors indefinite matrices: a non-positive pivot means the system is not SPD.
    if (solver.info() != Eigen::Success || !(solver.vectorD().minCoeff() > 0))
      return fail({"the Laplacian system is not positive definite (degenerate component mesh)"});
  }

  // Frames: one per vertex (surface) or one for all (component).
  std::vector<Mat3d> frames;
  if (!input.rim_rotation.empty()) {
    frames.assign(n, Mat3d::Identity());
    for (size_t k = 0; k < input.rim.size(); ++k)
      frames[input.rim[k]] = to_eigen(input.rim_rotation[k]);
    if (m > 0) {
      // Harmonic interpolation of the nine entries (Lipman et al. 2005), then back to SO(3).
      const Eigen::MatrixXd entries = solver.solve(rim_terms(system, edges, input.rim_rotation));
      if (solver.info() != Eigen::Success || !entries.allFinite())
        return fail({"interpolating the rim frames failed (NaN in the solution)"});
      for (size_t v = 0; v < n; ++v) {
        if (system.row[v] == kNone) continue;
        const Eigen::RowVectorXd e = entries.row(system.row[v]);
        frames[v] = nearest_rotation(
            Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(e.data()));
      }
    }
  } else {
    Mat3d r;
    if (!best_fit_rotation(input.rest, input.rim, input.rim_target, r))
      return fail({"the rim is degenerate (collinear or a point): no best-fit component rotation"});
    frames.assign(1, r);
  }
  for (const Mat3d& f : frames)
    result.max_rotation_deg = std::max(result.max_rotation_deg, rotation_angle_deg(f));
  if (m == 0) return make_result(std::move(result), {});

  // Eq. 7: L_II·X_I = δ̃_I − L_IB·X_B, three right-hand sides on the one factorisation.
  const Eigen::MatrixXd rhs =
      rotated_laplacian(input, system, edges, frames) + rim_terms(system, edges, input.rim_target);
  const Eigen::MatrixXd x = solver.solve(rhs);
  if (solver.info() != Eigen::Success || !x.allFinite())
    return fail({"the deformation solve failed (NaN in the solution)"});
  for (size_t v = 0; v < n; ++v) {
    const int32_t r = system.row[v];
    if (r != kNone) result.positions[v] = {x(r, 0), x(r, 1), x(r, 2)};
  }
  return make_result(std::move(result), {});
}

Mat3 minimal_rotation(const Vec3& a, const Vec3& b) {
  Eigen::Vector3d u = to_eigen(a), w = to_eigen(b);
  if (!(u.norm() > 0) || !(w.norm() > 0) || !u.allFinite() || !w.allFinite())
    return from_eigen(Mat3d::Identity());
  u.normalize();
  w.normalize();
  if (u == w) return from_eigen(Mat3d::Identity());  // exact, whatever the FPU contracts
  const Eigen::Vector3d v = u.cross(w);
  // 1 + cos θ as ½|a + b|²: accurate near the half turn, where 1 + a·b cancels.
  const double one_plus_cos = 0.5 * (u + w).squaredNorm();
  if (one_plus_cos < 1e-18) {
    // Opposite: a half turn about an axis normal to a (any will do; take a stable one).
    Eigen::Index least;
    u.cwiseAbs().minCoeff(&least);
    const Eigen::Vector3d axis = u.cross(Eigen::Vector3d::Unit(least)).normalized();
    return from_eigen(2.0 * axis * axis.transpose() - Mat3d::Identity());
  }
  // Rodrigues with k = v/|v|, sin θ = |v|: R = I + [v]× + [v]×² / (1 + cos θ).
  Mat3d vx;
  vx << 0, -v(2), v(1), v(2), 0, -v(0), -v(1), v(0), 0;
  return from_eigen(Mat3d::Identity() + vx + vx * vx / one_plus_cos);
}

}  // namespace semanticmesh::fusion
