#include "semanticmesh/synth/facade_block.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unordered_map>

#include "components_plan.hpp"
#include "random.hpp"

namespace semanticmesh::synth {
namespace {

using detail::Rng;

// One side of the cube on the integer lattice [0, n]³: its corner, two lattice
// directions a and b with a × b pointing outward, and that outward normal.
struct Side {
  std::array<int, 3> corner, a, b;
  Vec3 normal;
};

constexpr Side kSides[6] = {
    {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 0}},   // +x (corner scaled by n below)
    {{0, 0, 0}, {0, 0, 1}, {0, 1, 0}, {-1, 0, 0}},  // -x
    {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}, {0, 1, 0}},   // +y
    {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}, {0, -1, 0}},  // -y
    {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},   // roof
    {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, -1}},  // floor
};

}  // namespace

FacadeBlock make_facade_block(const FacadeBlockOptions& o) {
  FacadeBlock block;
  const int n =
      std::max(2, static_cast<int>(std::lround(std::sqrt(static_cast<double>(o.faces) / 12.0))));
  const double cell = o.cell, half = 0.5 * n * cell;
  block.side = n * cell;
  MeshSoup& m = block.mesh;
  Material mat;
  mat.name = "facade";
  mat.diffuse = std::array<double, 3>{0.8, 0.78, 0.72};
  m.materials.push_back(mat);

  // Lattice points on cube edges are shared by two or three sides and stay exact, so the
  // box closes; inner points get the noise.
  std::unordered_map<uint64_t, int32_t> vertex_of;
  const auto key = [n](int x, int y, int z) {
    return (static_cast<uint64_t>(x) * (n + 1) + static_cast<uint64_t>(y)) * (n + 1) +
           static_cast<uint64_t>(z);
  };
  for (const Side& side : kSides) {
    std::array<int, 3> corner{};
    for (int k = 0; k < 3; ++k)
      corner[k] = side.corner[k] * n;
    std::vector<int32_t> ids((n + 1) * (n + 1)), uvs((n + 1) * (n + 1));
    for (int t = 0; t <= n; ++t) {
      for (int s = 0; s <= n; ++s) {
        std::array<int, 3> l{};
        for (int k = 0; k < 3; ++k)
          l[k] = corner[k] + s * side.a[k] + t * side.b[k];
        const uint64_t id = key(l[0], l[1], l[2]);
        auto [it, fresh] = vertex_of.try_emplace(id, static_cast<int32_t>(m.positions.size()));
        if (fresh) {
          Vec3 p{l[0] * cell - half, l[1] * cell - half, l[2] * cell};
          if (s > 0 && s < n && t > 0 && t < n) {
            Rng rng = Rng::stream(o.seed, id, 11);
            const double ja = rng.uniform(-o.jitter, o.jitter) * cell;
            const double jb = rng.uniform(-o.jitter, o.jitter) * cell;
            const double d = o.noise * rng.normal();
            for (int k = 0; k < 3; ++k)
              p[k] += ja * side.a[k] + jb * side.b[k] + d * side.normal[k];
          }
          m.positions.push_back(p);
        }
        ids[t * (n + 1) + s] = it->second;
        uvs[t * (n + 1) + s] = static_cast<int32_t>(m.texcoords.size());
        m.texcoords.push_back({static_cast<double>(s) / n, static_cast<double>(t) / n});
      }
    }
    for (int t = 0; t < n; ++t) {
      for (int s = 0; s < n; ++s) {
        const int i00 = t * (n + 1) + s, i10 = i00 + 1, i01 = i00 + n + 1, i11 = i01 + 1;
        // Alternate the diagonal so no direction is favoured.
        if ((s + t) % 2 == 0) {
          m.add_triangle({ids[i00], ids[i10], ids[i11]}, 0, kNone, {uvs[i00], uvs[i10], uvs[i11]});
          m.add_triangle({ids[i00], ids[i11], ids[i01]}, 0, kNone, {uvs[i00], uvs[i11], uvs[i01]});
        } else {
          m.add_triangle({ids[i00], ids[i10], ids[i01]}, 0, kNone, {uvs[i00], uvs[i10], uvs[i01]});
          m.add_triangle({ids[i10], ids[i11], ids[i01]}, 0, kNone, {uvs[i10], uvs[i11], uvs[i01]});
        }
      }
    }
  }

  const detail::StandardSize size = detail::standard_size(SemanticClass::Window);
  const double L = block.side;
  std::vector<double> along, up_the_wall;
  for (double s = o.margin + size.width / 2; s + size.width / 2 <= L - o.margin + 1e-9; s += o.bay)
    along.push_back(s);
  for (double z = o.margin + size.height / 2; z + size.height / 2 <= L - o.margin + 1e-9;
       z += o.floor_height)
    up_the_wall.push_back(z);
  const Vec3 walls[4] = {{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};  // walking round
  int count = 0;
  for (double z : up_the_wall) {
    for (const Vec3& normal : walls) {
      const Vec3 right{-normal[1], normal[0], 0};  // up × normal, up = +z
      for (double s : along) {
        Placement p;
        char id[16];
        std::snprintf(id, sizeof id, "w%06d", ++count);
        p.id = id;
        p.component = "window";
        p.centre = {normal[0] * half + right[0] * (s - half),
                    normal[1] * half + right[1] * (s - half), z};
        p.normal = normal;
        p.up = {0, 0, 1};
        p.width = size.width;
        p.height = size.height;
        block.placements.push_back(std::move(p));
      }
    }
  }
  return block;
}

}  // namespace semanticmesh::synth
