#pragma once
/// \file
/// Math vocabulary of gale: Eigen double-precision vectors, quaternions and matrices.
/// World frame is right-handed and Z-up. All quantities are SI.

#include <Eigen/Geometry>

namespace gale {

using Vec3 = Eigen::Vector3d;     ///< 3-vector (unit depends on use: m, m/s, N, ...).
using Quat = Eigen::Quaterniond;  ///< Rotation; files store it as (w, x, y, z).
using Mat3 = Eigen::Matrix3d;     ///< 3x3 matrix (inertia in kg m^2, Jacobians, rotations).

/// Skew-symmetric cross-product matrix: skew(a) * b == a.cross(b).
inline Mat3 skew(const Vec3& a) {
  Mat3 m;
  m << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return m;
}

}  // namespace gale
