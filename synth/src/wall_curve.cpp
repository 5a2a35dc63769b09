#include "wall_curve.hpp"

#include <algorithm>
#include <cmath>

namespace semanticmesh::synth::detail {

WallCurve WallCurve::line(Point2 a, Point2 b) {
  WallCurve w;
  w.kind = Kind::Line;
  w.a = a;
  w.b = b;
  w.length = std::hypot(b[0] - a[0], b[1] - a[1]);
  return w;
}

WallCurve WallCurve::arc(Point2 centre, double radius, double angle0, double sweep) {
  WallCurve w;
  w.kind = Kind::Arc;
  w.centre = centre;
  w.radius = radius;
  w.angle0 = angle0;
  w.sweep = sweep;
  w.length = std::abs(sweep) * radius;
  w.a = {centre[0] + radius * std::cos(angle0), centre[1] + radius * std::sin(angle0)};
  w.b = {centre[0] + radius * std::cos(angle0 + sweep),
         centre[1] + radius * std::sin(angle0 + sweep)};
  if (std::abs(sweep) >= 6.283185307179586 - 1e-12) w.b = w.a;  // a full circle closes exactly
  return w;
}

Point2 WallCurve::point(double s) const {
  if (s <= 0) return a;
  if (s >= length) return b;
  const double t = s / length;
  if (kind == Kind::Line) return {a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t};
  const double angle = angle0 + sweep * t;
  return {centre[0] + radius * std::cos(angle), centre[1] + radius * std::sin(angle)};
}

Point2 WallCurve::tangent(double s) const {
  if (kind == Kind::Line) return {(b[0] - a[0]) / length, (b[1] - a[1]) / length};
  const double angle = angle0 + sweep * std::clamp(s / length, 0.0, 1.0);
  const double dir = sweep > 0 ? 1.0 : -1.0;
  return {-std::sin(angle) * dir, std::cos(angle) * dir};
}

Point2 WallCurve::outward(double s) const {
  const Point2 t = tangent(s);
  return {t[1], -t[0]};
}

Ring footprint_ring(const WallRing& ring, double arc_step) {
  Ring out;
  for (const WallCurve& w : ring) {
    out.push_back(w.a);
    if (w.kind == WallCurve::Kind::Arc) {
      const int n = std::max(2, static_cast<int>(std::ceil(w.length / arc_step)));
      for (int i = 1; i < n; ++i)
        out.push_back(w.point(w.length * i / n));
    }
  }
  return out;
}

}  // namespace semanticmesh::synth::detail
