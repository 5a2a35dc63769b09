#include "surface_scale.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "semanticmesh/core/vec_math.hpp"

namespace semanticmesh::fusion::detail {
namespace {

int64_t cell(double v, double size) {
  return static_cast<int64_t>(std::floor(v / size));
}

}  // namespace

FaceSample face_sample(const Vec3& a, const Vec3& b, const Vec3& c) {
  FaceSample s;
  for (int k = 0; k < 3; ++k)
    s.centroid[k] = (a[k] + b[k] + c[k]) / 3;
  const Vec3 n = cross(sub(b, a), sub(c, a));
  const double len = norm(n);
  s.area = 0.5 * len;
  if (len > 0) s.normal = scale(n, 1.0 / len);
  return s;
}

void add_face_samples(const Vec3& a, const Vec3& b, const Vec3& c, double max_edge,
                      const Vec3& centre, double reach, std::vector<FaceSample>& out) {
  const double ab = norm(sub(b, a)), bc = norm(sub(c, b)), ca = norm(sub(a, c));
  const double longest = std::max({ab, bc, ca});
  // The piece's corners are within its longest edge of each other: far enough from the
  // centre, no part of it comes near.
  if (norm(sub(a, centre)) > reach + longest) return;
  if (longest <= max_edge || !(max_edge > 0)) {
    out.push_back(face_sample(a, b, c));
    return;
  }
  if (ab == longest) {
    const Vec3 m = scale(add(a, b), 0.5);
    add_face_samples(a, m, c, max_edge, centre, reach, out);
    add_face_samples(m, b, c, max_edge, centre, reach, out);
  } else if (bc == longest) {
    const Vec3 m = scale(add(b, c), 0.5);
    add_face_samples(a, b, m, max_edge, centre, reach, out);
    add_face_samples(a, m, c, max_edge, centre, reach, out);
  } else {
    const Vec3 m = scale(add(c, a), 0.5);
    add_face_samples(a, b, m, max_edge, centre, reach, out);
    add_face_samples(m, b, c, max_edge, centre, reach, out);
  }
}

uint64_t cell_key(int64_t x, int64_t y, int64_t z) {
  const auto pack = [](int64_t v) {
    return static_cast<uint64_t>(v + (int64_t{1} << 20)) & 0x1FFFFFull;
  };
  return pack(x) | pack(y) << 21 | pack(z) << 42;
}

SmoothedNormals::SmoothedNormals(const std::vector<FaceSample>& faces, double rho, const Vec3& wall,
                                 double min_cos)
    : rho_(rho > 0 ? rho : 1e-9), cell_(0.5 * rho_) {
  for (const FaceSample& f : faces) {
    const Vec3& c = f.centroid;
    Cell& into = cells_[cell_key(cell(c[0], cell_), cell(c[1], cell_), cell(c[2], cell_))];
    into.all = add(into.all, scale(f.normal, f.area));
    if (dot(f.normal, wall) >= min_cos) into.wall = add(into.wall, scale(f.normal, f.area));
    if (f.area > into.largest_area) {
      into.largest_area = f.area;
      into.largest = f.normal;
    }
  }
}

Vec3 SmoothedNormals::sum(const Vec3& p, bool wall_only) const {
  // The cells whose centre is within rho: about a quarter of the 5 x 5 x 5 around p, so
  // the distance is checked before the cell is looked up.
  Vec3 total{0, 0, 0};
  const int64_t cx = cell(p[0], cell_), cy = cell(p[1], cell_), cz = cell(p[2], cell_);
  const auto centre = [&](int64_t x, int64_t y, int64_t z) {
    return Vec3{(static_cast<double>(x) + 0.5) * cell_, (static_cast<double>(y) + 0.5) * cell_,
                (static_cast<double>(z) + 0.5) * cell_};
  };
  for (int64_t x = cx - 2; x <= cx + 2; ++x) {
    for (int64_t y = cy - 2; y <= cy + 2; ++y) {
      for (int64_t z = cz - 2; z <= cz + 2; ++z) {
        if (norm(sub(centre(x, y, z), p)) > rho_) continue;
        const auto it = cells_.find(cell_key(x, y, z));
        if (it != cells_.end()) total = add(total, wall_only ? it->second.wall : it->second.all);
      }
    }
  }
  const double len = norm(total);
  if (len > 0) return scale(total, 1.0 / len);
  // None near (or they cancel out): the nearest cell's largest face.
  double nearest = std::numeric_limits<double>::infinity();
  Vec3 fallback{0, 0, 0};
  for (int64_t x = cx - 2; x <= cx + 2; ++x) {
    for (int64_t y = cy - 2; y <= cy + 2; ++y) {
      for (int64_t z = cz - 2; z <= cz + 2; ++z) {
        const auto it = cells_.find(cell_key(x, y, z));
        if (it == cells_.end()) continue;
        const double d = norm(sub(centre(x, y, z), p));
        if (d < nearest) {
          nearest = d;
          fallback = it->second.largest;
        }
      }
    }
  }
  return fallback;
}

Vec3 SmoothedNormals::at(const Vec3& p) const {
  return sum(p, false);
}

Vec3 SmoothedNormals::along(const Vec3& p) const {
  return sum(p, true);
}

namespace {

// Tukey's biweight of each sample's residual, its scale from the area-weighted median of
// the absolute residuals (1.4826 MAD for a Gaussian).
void biweight(const std::vector<FaceSample>& samples, const std::vector<double>& residual,
              double total_area, std::vector<double>& weight) {
  std::vector<std::pair<double, double>> dist;  // (|residual|, area)
  for (size_t i = 0; i < samples.size(); ++i)
    dist.push_back({std::abs(residual[i]), samples[i].area});
  // The weighted median by selection, not a sort: a dense patch gives 10^4 samples a fit
  // and the fit reweights them six times. Each step keeps the side of the pivot that
  // holds the half-area point.
  double below = 0;  // the area of what was cut away below [lo, hi)
  auto lo = dist.begin(), hi = dist.end();
  double median = dist.back().first;
  while (hi - lo > 1) {
    const auto mid = lo + (hi - lo) / 2;
    std::nth_element(lo, mid, hi);
    double left = below;
    for (auto it = lo; it != mid; ++it)
      left += it->second;
    if (left >= 0.5 * total_area) {
      hi = mid;
    } else if (left + mid->second >= 0.5 * total_area) {
      lo = mid;
      hi = mid + 1;
    } else {
      below = left + mid->second;
      lo = mid + 1;
    }
  }
  if (lo != dist.end()) median = lo->first;
  const double cutoff = 4.685 * std::max(1.4826 * median, 1e-9);
  for (size_t i = 0; i < samples.size(); ++i) {
    const double r = std::abs(residual[i]) / cutoff;
    weight[i] = r < 1 ? (1 - r * r) * (1 - r * r) : 0;
  }
}

}  // namespace

PlaneFit fit_plane_robust(const std::vector<FaceSample>& samples, const Vec3& normal_hint) {
  PlaneFit fit;
  double total_area = 0;
  Vec3 mean_normal{0, 0, 0};
  for (const FaceSample& s : samples) {
    total_area += s.area;
    mean_normal = add(mean_normal, scale(s.normal, s.area));
  }
  if (samples.empty() || !(total_area > 0)) return fit;
  std::vector<double> weight(samples.size(), 1.0);
  Vec3 normal = normal_hint;
  Vec3 origin{0, 0, 0};
  // Least squares, then four rounds of the biweight: enough for the fit to settle on the
  // wall when a third of the ring's area is a recess's reveal or a spike.
  for (int round = 0; round < 5; ++round) {
    double wsum = 0;
    Vec3 c{0, 0, 0};
    for (size_t i = 0; i < samples.size(); ++i) {
      const double w = weight[i] * samples[i].area;
      wsum += w;
      c = add(c, scale(samples[i].centroid, w));
    }
    if (!(wsum > 0)) break;
    c = scale(c, 1.0 / wsum);
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (size_t i = 0; i < samples.size(); ++i) {
      const double w = weight[i] * samples[i].area;
      const Vec3 d = sub(samples[i].centroid, c);
      const Eigen::Vector3d e(d[0], d[1], d[2]);
      cov += w * e * e.transpose();
      // A triangle is not a point: its own spread in its plane keeps a ring of a few
      // large faces (or faces all on one line) from giving an arbitrary normal.
      const Eigen::Vector3d n(samples[i].normal[0], samples[i].normal[1], samples[i].normal[2]);
      cov += w * samples[i].area / 6.0 * (Eigen::Matrix3d::Identity() - n * n.transpose());
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    const Eigen::Vector3d n = eig.eigenvectors().col(0);
    normal = {n(0), n(1), n(2)};
    origin = c;
    std::vector<double> residual(samples.size());
    for (size_t i = 0; i < samples.size(); ++i)
      residual[i] = dot(sub(samples[i].centroid, c), normal);
    biweight(samples, residual, total_area, weight);
  }
  if (dot(normal, mean_normal) < 0 || (norm(mean_normal) == 0 && dot(normal, normal_hint) < 0))
    normal = scale(normal, -1);
  double wsum = 0;
  for (size_t i = 0; i < samples.size(); ++i)
    wsum += weight[i] * samples[i].area;
  fit.ok = wsum > 0;
  fit.origin = origin;
  fit.normal = normal;
  return fit;
}

double HeightFit::height(double px, double py) const {
  return coef[0] + coef[1] * px + coef[2] * py + coef[3] * px * px + coef[4] * px * py +
         coef[5] * py * py;
}

Vec3 HeightFit::onto(const Vec3& p) const {
  const Vec3 d = sub(p, origin);
  return add(p, scale(normal, height(dot(d, x), dot(d, y)) - dot(d, normal)));
}

Vec3 HeightFit::normal_at(const Vec3& p) const {
  const Vec3 d = sub(p, origin);
  const double px = dot(d, x), py = dot(d, y);
  const double hx = coef[1] + 2 * coef[3] * px + coef[4] * py;
  const double hy = coef[2] + coef[4] * px + 2 * coef[5] * py;
  return normalized(sub(normal, add(scale(x, hx), scale(y, hy))));
}

HeightFit fit_height_robust(const std::vector<FaceSample>& samples, const Vec3& origin,
                            const Vec3& x, const Vec3& y, const Vec3& normal, bool quadric) {
  HeightFit fit;
  fit.origin = origin;
  fit.x = x;
  fit.y = y;
  fit.normal = normal;
  const int terms = quadric && samples.size() >= 12 ? 6 : 3;
  if (samples.size() < 3) return fit;
  std::vector<std::array<double, 6>> row(samples.size());
  std::vector<double> h(samples.size()), weight(samples.size(), 1.0);
  double total_area = 0;
  for (size_t i = 0; i < samples.size(); ++i) {
    const Vec3 d = sub(samples[i].centroid, origin);
    const double u = dot(d, x), v = dot(d, y);
    row[i] = {1, u, v, u * u, u * v, v * v};
    h[i] = dot(d, normal);
    total_area += samples[i].area;
  }
  if (!(total_area > 0)) return fit;
  Eigen::Matrix<double, 6, 1> coef = Eigen::Matrix<double, 6, 1>::Zero();
  // Least squares, then the biweight, as fit_plane_robust.
  for (int round = 0; round < 6; ++round) {
    // The normal equations' lower triangle summed in plain arrays (the plane uses their
    // top-left corner): a rank-one update of an Eigen matrix per sample was most of the
    // fit (194 of 319 M instructions on the dense Sceaux windows), and a dense patch
    // gives 10^4 samples six times over.
    std::array<double, 21> lower{};
    std::array<double, 6> rhs{};
    for (size_t i = 0; i < samples.size(); ++i) {
      const double w = weight[i] * samples[i].area;
      if (w == 0) continue;
      const std::array<double, 6>& r = row[i];
      size_t at = 0;
      for (size_t a = 0; a < 6; ++a) {
        const double wa = w * r[a];
        rhs[a] += wa * h[i];
        for (size_t b = 0; b <= a; ++b)
          lower[at++] += wa * r[b];
      }
    }
    Eigen::MatrixXd lhs(terms, terms);
    for (size_t a = 0, at = 0; a < 6; ++a) {
      for (size_t b = 0; b <= a; ++b, ++at) {
        if (a >= static_cast<size_t>(terms)) continue;
        lhs(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) = lower[at];
        lhs(static_cast<Eigen::Index>(b), static_cast<Eigen::Index>(a)) = lower[at];
      }
    }
    const Eigen::Map<const Eigen::Matrix<double, 6, 1>> atb(rhs.data());
    // A whisker of ridge keeps the quadratic terms tame when the samples lie on one line.
    lhs.diagonal().array() += 1e-12 * std::max(1.0, lhs.trace());
    const Eigen::VectorXd c = lhs.ldlt().solve(atb.head(terms));
    if (!c.allFinite()) break;
    coef.setZero();
    coef.head(terms) = c;
    fit.ok = true;
    std::vector<double> residual(samples.size());
    for (size_t i = 0; i < samples.size(); ++i) {
      double at = 0;
      for (size_t a = 0; a < 6; ++a)
        at += row[i][a] * coef(static_cast<Eigen::Index>(a));
      residual[i] = at - h[i];
    }
    biweight(samples, residual, total_area, weight);
  }
  for (int k = 0; k < 6; ++k)
    fit.coef[k] = coef(k);
  return fit;
}

}  // namespace semanticmesh::fusion::detail
