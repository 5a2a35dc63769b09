#include "photo_texture.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "plane2d.hpp"

namespace semanticmesh::fusion::detail {
namespace {

constexpr double kInside = -1e-9;  // smallest barycentric coordinate still counted inside

bool finite(const Vec2& p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]);
}

// Point location among the patch triangles in u: a uniform grid over their bounding
// boxes, about one triangle per cell. A point outside every triangle gets the one it is
// least outside of (the patch holds the rim, so that only happens by rounding).
class PlaneLocator {
 public:
  PlaneLocator(const std::vector<Tri>& tris, const std::vector<Vec2>& u) : tris_(tris), u_(u) {
    lo_ = {1e300, 1e300};
    Vec2 hi{-1e300, -1e300};
    for (size_t f = 0; f < tris.size(); ++f) {
      if (!usable(f)) continue;
      for (int32_t v : tris[f]) {
        for (int k = 0; k < 2; ++k) {
          lo_[k] = std::min(lo_[k], u[v][k]);
          hi[k] = std::max(hi[k], u[v][k]);
        }
      }
    }
    n_ = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(tris.size()))));
    for (int k = 0; k < 2; ++k)
      cell_[k] = std::max((hi[k] - lo_[k]) / n_, 1e-12);
    cells_.resize(static_cast<size_t>(n_) * n_);
    for (size_t f = 0; f < tris.size(); ++f) {
      if (!usable(f)) continue;
      std::array<int, 2> a{n_, n_}, b{-1, -1};
      for (int32_t v : tris[f]) {
        for (int k = 0; k < 2; ++k) {
          a[k] = std::min(a[k], index(u[v][k], k));
          b[k] = std::max(b[k], index(u[v][k], k));
        }
      }
      for (int i = a[0]; i <= b[0]; ++i) {
        for (int j = a[1]; j <= b[1]; ++j)
          cells_[static_cast<size_t>(j) * n_ + i].push_back(static_cast<int32_t>(f));
      }
    }
  }

  // The face holding p best (largest smallest barycentric coordinate), with p's
  // barycentric coordinates there; kNone only when the patch has no usable face.
  int32_t locate(const Vec2& p, std::array<double, 3>& bary) const {
    int32_t best = kNone;
    double best_min = -1e300;
    auto consider = [&](int32_t f) {
      const Tri& t = tris_[f];
      const auto b = barycentric(p, u_[t[0]], u_[t[1]], u_[t[2]]);
      const double m = std::min({b[0], b[1], b[2]});
      if (std::isfinite(m) && m > best_min) {
        best_min = m;
        best = f;
        bary = b;
      }
    };
    const int i = index(p[0], 0), j = index(p[1], 1);
    for (int32_t f : cells_[static_cast<size_t>(j) * n_ + i])
      consider(f);
    if (best_min < kInside) {
      for (size_t f = 0; f < tris_.size(); ++f) {
        if (usable(f)) consider(static_cast<int32_t>(f));
      }
    }
    return best;
  }

 private:
  bool usable(size_t f) const {
    const Tri& t = tris_[f];
    return finite(u_[t[0]]) && finite(u_[t[1]]) && finite(u_[t[2]]) &&
           orient2d(u_[t[0]], u_[t[1]], u_[t[2]]) != 0;
  }
  int index(double x, int k) const {
    return std::clamp(static_cast<int>(std::floor((x - lo_[k]) / cell_[k])), 0, n_ - 1);
  }

  const std::vector<Tri>& tris_;
  const std::vector<Vec2>& u_;
  Vec2 lo_{};
  std::array<double, 2> cell_{};
  int n_ = 1;
  std::vector<std::vector<int32_t>> cells_;
};

// Charts: faces joined across each edge whose ends carry the same texture coordinates
// (and the same material) on both sides.
std::vector<int32_t> charts(const SurfaceTexture& s) {
  const auto& tris = *s.triangles;
  std::vector<int32_t> parent(tris.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto root = [&](int32_t f) {
    while (parent[f] != f)
      f = parent[f] = parent[parent[f]];
    return f;
  };
  const auto uv_at = [&](size_t f, int32_t v) {
    for (int k = 0; k < 3; ++k) {
      if (tris[f][k] == v) return (*s.uv)[f][k];
    }
    return Vec2{NAN, NAN};
  };
  std::map<std::pair<int32_t, int32_t>, size_t> first_face;
  for (size_t f = 0; f < tris.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int32_t a = tris[f][k], b = tris[f][(k + 1) % 3];
      const auto [it, fresh] = first_face.try_emplace({std::min(a, b), std::max(a, b)}, f);
      if (fresh) continue;
      const size_t g = it->second;
      if ((*s.material)[f] == (*s.material)[g] && uv_at(f, a) == uv_at(g, a) &&
          uv_at(f, b) == uv_at(g, b))
        parent[root(static_cast<int32_t>(f))] = root(static_cast<int32_t>(g));
    }
  }
  std::vector<int32_t> chart(tris.size());
  for (size_t f = 0; f < tris.size(); ++f)
    chart[f] = root(static_cast<int32_t>(f));
  return chart;
}

bool textured(const SurfaceTexture& s, int32_t f) {
  if (f == kNone || (*s.material)[f] == kNone) return false;
  for (const Vec2& uv : (*s.uv)[f]) {
    if (!finite(uv)) return false;
  }
  return true;
}

Vec2 interpolate(const std::array<Vec2, 3>& uv, const std::array<double, 3>& b) {
  return {b[0] * uv[0][0] + b[1] * uv[1][0] + b[2] * uv[2][0],
          b[0] * uv[0][1] + b[1] * uv[1][1] + b[2] * uv[2][1]};
}

}  // namespace

PhotoTexture photo_texture(const SurfaceTexture& surface, const std::vector<Vec2>& vertex_u,
                           const std::vector<Tri>& faces) {
  PhotoTexture out;
  const auto& tris = *surface.triangles;
  bool any = false;
  for (size_t f = 0; f < tris.size() && !any; ++f)
    any = textured(surface, static_cast<int32_t>(f));
  if (!any) {  // an untextured mesh pays for nothing more
    out.problem = "the surface under it has no texture (no texture coordinates or image)";
    return out;
  }
  const auto& u = *surface.u;
  const PlaneLocator locator(tris, u);
  const std::vector<int32_t> chart = charts(surface);
  out.uv.reserve(faces.size());
  out.material.reserve(faces.size());
  // Each vertex is located once: a vertex has about six corners.
  std::vector<int32_t> holder(vertex_u.size(), kNone - 1);  // kNone - 1: not located yet
  std::vector<std::array<double, 3>> holder_bary(vertex_u.size());
  for (const Tri& t : faces) {
    Vec2 c{0, 0};
    for (int32_t v : t) {
      c[0] += vertex_u[v][0] / 3;
      c[1] += vertex_u[v][1] / 3;
    }
    std::array<double, 3> b{};
    const int32_t home = locator.locate(c, b);
    if (!textured(surface, home)) {
      out.problem = "the surface under part of it has no texture (no texture coordinates or image)";
      return out;
    }
    std::array<Vec2, 3> uv{};
    for (int k = 0; k < 3; ++k) {
      const Vec2& p = vertex_u[t[k]];
      if (holder[t[k]] == kNone - 1) holder[t[k]] = locator.locate(p, holder_bary[t[k]]);
      int32_t f = holder[t[k]];
      b = holder_bary[t[k]];
      if (f == kNone || chart[f] != chart[home] || !textured(surface, f)) {
        // Across a seam (or off the patch): the home triangle's mapping, extended.
        if (f != kNone && chart[f] != chart[home]) ++out.seam_corners;
        f = home;
        const Tri& h = tris[home];
        b = barycentric(p, u[h[0]], u[h[1]], u[h[2]]);
      }
      uv[k] = interpolate((*surface.uv)[f], b);
    }
    out.uv.push_back(uv);
    out.material.push_back((*surface.material)[home]);
  }
  return out;
}

}  // namespace semanticmesh::fusion::detail
