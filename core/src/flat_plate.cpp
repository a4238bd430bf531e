#include <algorithm>
#include <cmath>
#include <numbers>

#include "gale/core/aero.h"
#include "aero_kernels.h"

namespace gale {
namespace {

constexpr double kPi = std::numbers::pi;

// C2 smooth step from 0 at x <= 0 to 1 at x >= 1.
double smootherStep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (x * (6.0 * x - 15.0) + 10.0);
}

// Derivative of smootherStep: 30 x^2 (1 - x)^2 inside (0, 1), zero outside.
double smootherStepSlope(double x) {
  if (!(x > 0.0 && x < 1.0)) return 0.0;
  const double y = x * (1.0 - x);
  return 30.0 * y * y;
}

}  // namespace

double plateLiftSlope(double aspectRatio, double sweep) {
  const double a = aspectRatio / (2.0 * std::cos(sweep));
  return kPi * aspectRatio / (1.0 + std::sqrt(1.0 + a * a));
}

double plateNormalForceCoefficient(double sideRatio) {
  return 1.11 + 0.018 * std::min(sideRatio, 50.0);
}

PlateCoefficients plateCoefficients(double alpha, double aspectRatio, double sweep,
                                    double sideRatio, const FlatPlateParams& p) {
  const double absAlpha = std::abs(alpha);
  const double s = std::sin(alpha), c = std::cos(alpha);
  // Attached flow: Rhodes' linear lift and induced drag.
  const double slope = p.liftSlope ? *p.liftSlope : plateLiftSlope(aspectRatio, sweep);
  const double clAttached = slope * alpha;
  const double cdAttached = p.zeroLiftDrag + clAttached * clAttached / (kPi * aspectRatio * p.oswald);
  // Separated flow: a normal force C_N sin(alpha) plus skin friction along the plate.
  const double cn = plateNormalForceCoefficient(sideRatio);
  const double clSeparated = cn * s * c;
  const double cdSeparated = cn * s * s + p.zeroLiftDrag * c * c;
  const double w = smootherStep((absAlpha - (p.stallAngle - p.stallWidth)) / (2.0 * p.stallWidth));
  PlateCoefficients out;
  out.lift = (1.0 - w) * clAttached + w * clSeparated;
  out.drag = (1.0 - w) * cdAttached + w * cdSeparated;
  out.centerOfPressure = 0.25 + 0.25 * std::sin(absAlpha);
  return out;
}

namespace detail {

// One evaluation: the force of plateCoefficients and the construction of docs/aerodynamics.md,
// with sin(alpha) = v . n, cos(alpha) = sqrt(1 - sin^2) and cos(sweep) = |f . chord| taken as
// they are instead of through asin/acos and back, and the Jacobian dF/dV_rel in closed form.
//
// With U = |V|, v = V / U, s = sin(alpha), m = n - s v (the lift direction, |m| = cos(alpha)),
// F = K U^2 H, H = C_D v + lambda m, lambda = C_L / |m|, K = rho S / 2. The coefficients depend
// on s and, through the lift slope, on sigma = cos(sweep). With P = Id - v v^T,
// U ds/dV = m^T and U dsigma/dV = g^T = (chord - sigma f)^T / |f_unnormalised|, so
// J = K U [2 H v^T + v (C_D,s m + C_D,sigma g)^T + (C_D - lambda s) P
//          + m (lambda_s m + lambda_sigma g)^T - lambda v m^T],
// which satisfies J V = 2 F (the force is quadratic in V at a fixed direction).
AeroLoad flatPlateLoad(const Vec3& vRel, const Vec3& center, const Vec3& n, const Vec3& axisA,
                       const Vec3& axisB, const FlatPlateParams& p, const Fluid& fluid,
                       bool withJacobian) {
  AeroLoad load;
  load.point = center;
  const double speed = vRel.norm();
  if (!(speed > 1e-12)) return load;  // no force; its derivative at V = 0 is zero too
  const double invSpeed = 1.0 / speed;
  const Vec3 v = vRel * invSpeed;
  const double s = std::clamp(v.dot(n), -1.0, 1.0);
  const double alpha = std::asin(s);
  const double c = std::sqrt(std::max(0.0, 1.0 - s * s));
  // In-plane flow picks the chord axis (the one closer to it, pointing downstream).
  const Vec3 inPlaneRaw = v - s * n;
  const double inPlaneNorm = inPlaneRaw.norm();
  const bool edgeOn = inPlaneNorm > 1e-9;
  const double invInPlane = edgeOn ? 1.0 / inPlaneNorm : 0.0;
  const Vec3 f = edgeOn ? Vec3(inPlaneRaw * invInPlane) : Vec3(axisA);
  const double fa = f.dot(axisA), fb = f.dot(axisB);
  const bool chordIsA = std::abs(fa) >= std::abs(fb);
  const Vec3 chordAxis =
      chordIsA ? Vec3(fa >= 0.0 ? axisA : -axisA) : Vec3(fb >= 0.0 ? axisB : -axisB);
  const double chord = chordIsA ? p.sizeA : p.sizeB;
  const double span = chordIsA ? p.sizeB : p.sizeA;
  const double cosSweep = std::clamp(std::abs(chordIsA ? fa : fb), 0.0, 1.0);

  // plateCoefficients(alpha, span / chord, sweep, sideRatio, p), term by term; the attached-flow
  // terms only where they count (w < 1).
  const double absAlpha = std::abs(alpha);
  const double invBlendWidth = 0.5 / p.stallWidth;
  const double blendX = (absAlpha - (p.stallAngle - p.stallWidth)) * invBlendWidth;
  const double w = smootherStep(blendX);
  const double attached = 1.0 - w;
  double aspect = 0.0, half = 0.0, root = 0.0, slope = 0.0, clAttached = 0.0, induced = 0.0,
         cdAttached = 0.0;
  if (attached > 0.0) {
    aspect = span / chord;
    if (p.liftSlope) {
      slope = *p.liftSlope;
    } else {
      half = aspect / (2.0 * cosSweep);
      root = std::sqrt(1.0 + half * half);
      slope = kPi * aspect / (1.0 + root);
    }
    clAttached = slope * alpha;
    induced = 1.0 / (kPi * aspect * p.oswald);
    cdAttached = p.zeroLiftDrag + clAttached * clAttached * induced;
  }
  const double ratio = p.sizeA / p.sizeB;
  const double cn = plateNormalForceCoefficient(ratio >= 1.0 ? ratio : p.sizeB / p.sizeA);
  const double cdSeparated = cn * s * s + p.zeroLiftDrag * c * c;
  const double cd = attached * cdAttached + w * cdSeparated;
  const double cl = attached * clAttached + w * cn * s * c;
  const double centerOfPressure = 0.25 + 0.25 * std::abs(s);

  // Lift direction perpendicular to the flow, toward +n for positive alpha: n - (n.v) v.
  const Vec3 m = n - s * v;
  const double liftNorm = m.norm();
  const bool hasLift = liftNorm > 1e-9;
  const double invLift = hasLift ? 1.0 / liftNorm : 0.0;  // 1 / cos(alpha)
  const double lambda = cl * invLift;
  const double kq = 0.5 * fluid.density * speed * speed * (p.sizeA * p.sizeB);  // q S
  const Vec3 h = cd * v + lambda * m;
  load.force = kq * h;
  load.point = center + (centerOfPressure - 0.5) * chord * chordAxis;
  if (!withJacobian) return load;

  // Derivatives of C_D and lambda with respect to s (sigma fixed) and sigma (s fixed).
  const double invC = invLift;
  const double sign = alpha >= 0.0 ? 1.0 : -1.0;
  const double wS = smootherStepSlope(blendX) * invBlendWidth * sign * invC;  // dw/ds
  double cdS = w * 2.0 * (cn - p.zeroLiftDrag) * s + wS * (cdSeparated - cdAttached);
  double lambdaS = hasLift ? w * cn + wS * cn * s : 0.0;
  double cdSigma = 0.0, lambdaSigma = 0.0;
  if (attached > 0.0) {
    cdS += attached * 2.0 * clAttached * induced * slope * invC;
    if (hasLift)
      lambdaS += attached * (slope * invC * invC + clAttached * s * invC * invC * invC) -
                 wS * clAttached * invC;
    if (!p.liftSlope && edgeOn) {
      // d slope / d sigma of pi A / (1 + R), R = sqrt(1 + (A / (2 sigma))^2):
      // slope (A / (2 sigma))^2 / ((1 + R) R sigma).
      const double slopeSigma = slope * half * half / ((1.0 + root) * root * cosSweep);
      cdSigma = attached * 2.0 * clAttached * induced * alpha * slopeSigma;
      if (hasLift) lambdaSigma = attached * alpha * slopeSigma * invC;
    }
  }
  const Vec3 g = (chordAxis - cosSweep * f) * invInPlane;  // zero when not edgeOn
  const double diag = cd - lambda * s;
  const Vec3 left = 2.0 * h - diag * v;                  // multiplies v^T
  const Vec3 rowV = cdS * m + cdSigma * g - lambda * m;  // v times this^T
  const Vec3 rowM = lambdaS * m + lambdaSigma * g;       // m times this^T
  const double scale = kq * invSpeed;                    // K U
  load.jacobian.noalias() = scale * (left * v.transpose() + v * rowV.transpose() +
                                     m * rowM.transpose());
  load.jacobian.diagonal().array() += scale * diag;
  return load;
}

}  // namespace detail

AeroLoad flatPlate(const Vec3& vRel, const Vec3& center, const Vec3& n, const Vec3& axisA,
                   const Vec3& axisB, const FlatPlateParams& p, const Fluid& fluid) {
  return detail::flatPlateLoad(vRel, center, n, axisA, axisB, p, fluid, true);
}

}  // namespace gale
