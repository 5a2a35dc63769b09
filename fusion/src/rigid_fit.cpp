#include "rigid_fit.hpp"

#include <Eigen/Dense>

#include "semanticmesh/core/vec_math.hpp"

namespace semanticmesh::fusion::detail {

Vec3 RigidMotion::rotate(const Vec3& v) const {
  return {dot(rows[0], v), dot(rows[1], v), dot(rows[2], v)};
}

Vec3 RigidMotion::apply(const Vec3& p) const {
  return add(to_centroid, rotate(sub(p, from_centroid)));
}

RigidMotion best_rigid_motion(const std::vector<Vec3>& from, const std::vector<Vec3>& to) {
  RigidMotion m;
  if (from.empty() || from.size() != to.size()) return m;
  const double n = static_cast<double>(from.size());
  for (size_t i = 0; i < from.size(); ++i) {
    m.from_centroid = add(m.from_centroid, scale(from[i], 1 / n));
    m.to_centroid = add(m.to_centroid, scale(to[i], 1 / n));
  }
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < from.size(); ++i) {
    const Vec3 p = sub(from[i], m.from_centroid), q = sub(to[i], m.to_centroid);
    h += Eigen::Vector3d(p[0], p[1], p[2]) * Eigen::Vector3d(q[0], q[1], q[2]).transpose();
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
  const Eigen::Matrix3d r = svd.matrixV() * d * svd.matrixU().transpose();
  for (int i = 0; i < 3; ++i)
    m.rows[i] = {r(i, 0), r(i, 1), r(i, 2)};
  return m;
}

}  // namespace semanticmesh::fusion::detail
