#include "semanticmesh/synth/components.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "components_plan.hpp"

namespace semanticmesh::synth {
namespace {

struct Loop {
  double inset;  // from the rim rectangle, metres
  double z;      // along the outward normal
};

// Loops of the same vertex count, outermost (the rim) first, joined by bands and closed
// by a fan: the rim stays the one boundary loop. Seen from +z every loop runs
// counter-clockwise, which makes all faces face out of the wall.
MeshSoup framed_component(double width, double height, const std::vector<Loop>& loops) {
  const int nx = std::max(2, static_cast<int>(std::lround(width / 0.2)));
  const int ny = std::max(2, static_cast<int>(std::lround(height / 0.2)));
  const int per_loop = 2 * (nx + ny);
  MeshSoup m;
  for (const Loop& l : loops) {
    const double x0 = -width / 2 + l.inset, x1 = width / 2 - l.inset;
    const double y0 = -height / 2 + l.inset, y1 = height / 2 - l.inset;
    auto lerp = [](double a, double b, int i, int n) { return i == n ? b : a + (b - a) * i / n; };
    for (int i = 0; i < nx; ++i)
      m.positions.push_back({lerp(x0, x1, i, nx), y0, l.z});
    for (int i = 0; i < ny; ++i)
      m.positions.push_back({x1, lerp(y0, y1, i, ny), l.z});
    for (int i = 0; i < nx; ++i)
      m.positions.push_back({lerp(x1, x0, i, nx), y1, l.z});
    for (int i = 0; i < ny; ++i)
      m.positions.push_back({x0, lerp(y1, y0, i, ny), l.z});
  }
  for (size_t k = 0; k + 1 < loops.size(); ++k) {
    const auto a = static_cast<int32_t>(k * per_loop), b = static_cast<int32_t>((k + 1) * per_loop);
    for (int i = 0; i < per_loop; ++i) {
      const int32_t j = (i + 1) % per_loop;
      m.add_triangle({a + i, a + j, b + j});
      m.add_triangle({a + i, b + j, b + i});
    }
  }
  const Loop& last = loops.back();
  const auto centre = static_cast<int32_t>(m.positions.size());
  m.positions.push_back({0, 0, last.z});
  const auto c0 = static_cast<int32_t>((loops.size() - 1) * per_loop);
  for (int i = 0; i < per_loop; ++i)
    m.add_triangle({c0 + i, c0 + (i + 1) % per_loop, centre});
  return m;
}

Component make(const char* name, SemanticClass c, double depth, const std::vector<Loop>& loops) {
  const detail::StandardSize size = detail::standard_size(c);
  Component comp;
  comp.spec = {name, c, size.width, size.height, depth, std::string(name) + ".obj"};
  comp.mesh = framed_component(size.width, size.height, loops);
  const int32_t g = comp.mesh.group_index(group_name(c));
  for (int32_t& fg : comp.mesh.face_group)
    fg = g;
  return comp;
}

// A cornice: a band along an edge where two faces meet at a right angle (a façade and a
// flat roof at the eaves, two walls at a building's corner), its rim on both of them.
// Seen in the edge's frame (w out of the first face, h along it away from the second,
// the edge at w = h = 0), the rim runs `reach` down the first face and `reach` back on
// the second; the profile bulges out over the edge between them. The component's frame
// is the edge's turned by 45 degrees: z the bisector, y across the edge (so a placement
// poses it with the bisector as its normal, the edge through its centre), x along it.
// The rim is a V in that frame (z = -|y|): a bent component, fused on both faces.
Component cornice() {
  constexpr double length = 3.0, reach = 0.3;
  // Profile from the first face round the edge to the second, in (w, h).
  const std::vector<std::array<double, 2>> profile{
      {0, -reach}, {0.12, -reach + 0.02}, {0.2, -0.08}, {0.22, 0.06}, {0.1, 0.16}, {-reach, 0}};
  const double r2 = std::sqrt(0.5);
  auto frame = [&](double x, double w, double h) {
    return std::array<double, 3>{x, (h - w) * r2, (w + h) * r2};
  };
  const int nx = static_cast<int>(std::lround(length / 0.2));
  const auto np = static_cast<int32_t>(profile.size());
  MeshSoup m;
  for (int i = 0; i <= nx; ++i) {
    const double x = -length / 2 + length * i / nx;
    for (const auto& [w, h] : profile)
      m.positions.push_back(frame(x, w, h));
  }
  auto at = [&](int i, int32_t j) { return static_cast<int32_t>(i * np + j); };
  // The profile turns counter-clockwise about the edge in (w, h), and (x, w, h) is a
  // left-handed frame (x = h x w): each quad is wound (i, j) -> (i + 1, j) -> (i + 1, j + 1)
  // to face out.
  for (int i = 0; i < nx; ++i) {
    for (int32_t j = 0; j + 1 < np; ++j) {
      m.add_triangle({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.add_triangle({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  }
  // The ends: fans from the edge point, which the rim passes through.
  for (const int i : {0, nx}) {
    const auto corner = static_cast<int32_t>(m.positions.size());
    m.positions.push_back(frame(-length / 2 + length * i / nx, 0, 0));
    for (int32_t j = 0; j + 1 < np; ++j) {
      if (i == 0)
        m.add_triangle({corner, at(i, j), at(i, j + 1)});
      else
        m.add_triangle({corner, at(i, j + 1), at(i, j)});
    }
  }
  Component comp;
  double depth = 0;
  for (const auto& p : m.positions)
    depth = std::max(depth, p[2]);
  comp.spec = {
      "cornice",    SemanticClass::BuildingInstallation, length, 2 * reach * r2, depth + reach * r2,
      "cornice.obj"};
  comp.mesh = std::move(m);
  const int32_t g = comp.mesh.group_index(group_name(SemanticClass::BuildingInstallation));
  for (int32_t& fg : comp.mesh.face_group)
    fg = g;
  return comp;
}

}  // namespace

std::vector<Component> default_component_library() {
  return {
      make("window", SemanticClass::Window, 0.17, {{0, 0}, {0, 0.05}, {0.08, 0.05}, {0.08, -0.12}}),
      make("door", SemanticClass::Door, 0.18, {{0, 0}, {0, 0.03}, {0.06, 0.03}, {0.06, -0.15}}),
      make("balcony", SemanticClass::BuildingInstallation, 1.2,
           {{0, 0}, {0, 1.2}, {0.06, 1.2}, {0.06, 1.12}}),
      cornice(),
  };
}

}  // namespace semanticmesh::synth
