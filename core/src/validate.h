#pragma once
/// \file
/// Argument checks shared by gale_core's public entry points (Backend, AeroWorld): each throws
/// std::invalid_argument with a message naming the quantity. Private to gale_core.

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

#include "gale/core/math.h"

namespace gale::validate {

[[noreturn]] inline void fail(const std::string& message) { throw std::invalid_argument(message); }

inline void requireFinite(const Vec3& v, const char* what) {
  if (!v.allFinite()) fail(std::string(what) + " is not finite");
}

inline void requirePositive(double x, const char* what) {
  if (!(x > 0.0) || !std::isfinite(x)) fail(std::string(what) + " must be finite and > 0");
}

/// A mass (kg) and an inertia tensor (kg m^2): finite, positive, symmetric positive definite.
inline void requireMassProperties(double mass, const Mat3& inertia) {
  requirePositive(mass, "mass");
  if (!inertia.allFinite()) fail("inertia is not finite");
  if ((inertia - inertia.transpose()).norm() > 1e-9 * inertia.norm())
    fail("inertia must be symmetric");
  Eigen::SelfAdjointEigenSolver<Mat3> eig(inertia, Eigen::EigenvaluesOnly);
  if (!(eig.eigenvalues().minCoeff() > 0.0)) fail("inertia must be positive definite");
}

/// A finite non-zero direction scaled to unit length, by its largest component first so that
/// neither a huge nor a tiny vector over- or underflows on the way.
inline Vec3 unitDirection(const Vec3& v, const char* what) {
  requireFinite(v, what);
  const double largest = v.cwiseAbs().maxCoeff();
  if (!(largest > 0.0)) fail(std::string(what) + " must be non-zero");
  return (v / largest).normalized();
}

}  // namespace gale::validate
