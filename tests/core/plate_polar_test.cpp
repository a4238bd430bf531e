// The flat plate in the wind tunnel at every angle: no jump in C_L, C_D, C_M (or in the force and
// moment) when the angle of attack or the sideslip moves by 0.1 degree, for aspect ratios 0.5, 1,
// 2 and 6, and the plate's polar shaped as low-aspect-ratio plates measure.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gale/core/aero.h"
#include "gale/core/wind_tunnel.h"
#include "sanitized.h"
#include "scene_builders.h"

namespace gale {
namespace {

constexpr double kPi = std::numbers::pi;
double deg(double d) { return d * kPi / 180.0; }

// A plate of area 0.5 m^2 and aspect ratio `aspect` (span along body y / chord along body x).
Scene plateScene(double aspect) {
  const double chord = std::sqrt(0.5 / aspect), span = 0.5 / chord;
  Scene scene;
  scene.bodies.push_back(testing::plateBody("plate", Vec3(chord, span, 0.002), 0.2));
  return scene;
}

// Everything the tunnel reports that must not jump: the coefficients where they are defined
// (the lift axis y x v needs flow off the y axis) and the force and moment about the COM, in
// coefficient units (per q S and per q S c).
struct Reading {
  double values[9];
  int count;
};

Reading read(const Scene& scene, double alpha, double beta) {
  const double speed = 10.0;
  const TunnelPoint p = windTunnel(scene, 0, speed, alpha, beta);
  const AeroReference ref = aeroReference(scene, 0);
  const double qs = 0.5 * scene.world.fluid.density * speed * speed * ref.area;
  Reading r{{p.force.x() / qs, p.force.y() / qs, p.force.z() / qs,
             p.torque.x() / (qs * ref.length), p.torque.y() / (qs * ref.length),
             p.torque.z() / (qs * ref.length), p.lift, p.drag, p.moment},
            std::abs(std::cos(beta)) > 0.05 ? 9 : 6};
  return r;
}

// The largest change between neighbouring readings 0.1 degree apart. The smooth model's
// steepest change is the stall of the AR 6 plate, about 0.17 per degree (0.017 per step): the
// bound 0.03 allows that and catches any jump (the old chord switch jumped 0.4 in C_L).
constexpr double kStepBound = 0.03;

template <class AtStep>
double largestStep(AtStep at, int steps) {
  Reading previous = at(0);
  double largest = 0.0;
  for (int i = 1; i <= steps; ++i) {
    const Reading r = at(i);
    const int n = std::min(r.count, previous.count);
    for (int k = 0; k < n; ++k) {
      EXPECT_TRUE(std::isfinite(r.values[k])) << "step " << i << ", value " << k;
      largest = std::max(largest, std::abs(r.values[k] - previous.values[k]));
    }
    previous = r;
  }
  return largest;
}

TEST(PlatePolar, ContinuousInAlphaAndBetaAtEveryTenthOfADegree) {
  // The sanitizer build sweeps the two extreme aspect ratios only (tests/support/sanitized.h):
  // the same bound on every step of each sweep it runs.
  const std::vector<double> aspects = testing::unlessSanitized(
      std::vector<double>{0.5, 1.0, 2.0, 6.0}, std::vector<double>{0.5, 6.0});
  for (const double aspect : aspects) {
    const Scene scene = plateScene(aspect);
    for (const double beta : {0.0, 20.0, 44.6, 45.0, 60.0, 90.0, 135.0, -30.0}) {
      const double worst = largestStep(
          [&](int i) { return read(scene, deg(-180.0 + 0.1 * i), deg(beta)); }, 3600);
      EXPECT_LT(worst, kStepBound) << "A = " << aspect << ", alpha sweep at beta " << beta;
    }
    for (const double alpha : {0.0, 5.0, 10.0, 30.0, 60.0, 89.0, -15.0}) {
      const double worst = largestStep(
          [&](int i) { return read(scene, deg(alpha), deg(-180.0 + 0.1 * i)); }, 3600);
      EXPECT_LT(worst, kStepBound) << "A = " << aspect << ", beta sweep at alpha " << alpha;
    }
  }
}

TEST(PlatePolar, NoJumpAcrossTheDiagonalOfAnAspectRatioSixPlate) {
  // The case that used to jump: alpha 10 deg, 10 m/s, beta 44.55 -> 44.57 deg (C_L 0.433 ->
  // 0.032, the moment swapping axes). Now the change is of the order of the step: the chord
  // blend moves by at most 1.875 / 20 per degree, 0.2 % of the way in 0.02 degree.
  const Scene scene = plateScene(6.0);
  const TunnelPoint a = windTunnel(scene, 0, 10.0, deg(10.0), deg(44.55));
  const TunnelPoint b = windTunnel(scene, 0, 10.0, deg(10.0), deg(44.57));
  EXPECT_LT(std::abs(a.lift - b.lift), 1e-3);
  EXPECT_LT((a.torque - b.torque).norm(), 1e-2 * a.torque.norm());
}

TEST(PlatePolar, LowAspectRatioLiftPeaksLateAndHigh) {
  // Low-aspect-ratio plates reach C_L 1.0 to 1.2 near 30 to 35 degrees (Torres & Mueller 2004;
  // docs/validation.md, "Flat-plate polars"); an AR 6 plate stalls near 11 degrees, once.
  struct Expect {
    double aspect, lowest, highest, fromDeg, toDeg;
  };
  for (const Expect& e : {Expect{0.5, 0.95, 1.25, 30, 40}, Expect{1.0, 0.9, 1.25, 24, 33},
                          Expect{6.0, 0.7, 0.9, 8, 14}}) {
    double best = 0.0, at = 0.0;
    int peaks = 0;
    double before = 0.0, previous = 0.0;
    for (int i = 0; i <= 600; ++i) {
      const double a = 0.1 * i;
      const double cl = plateCoefficients(deg(a), e.aspect, 0.0, std::max(e.aspect, 1 / e.aspect),
                                          FlatPlateParams{})
                            .lift;
      if (i >= 2 && previous > before && previous > cl) ++peaks;  // a local maximum
      before = previous;
      previous = cl;
      if (cl > best) {
        best = cl;
        at = a;
      }
    }
    EXPECT_GE(best, e.lowest) << e.aspect;
    EXPECT_LE(best, e.highest) << e.aspect;
    EXPECT_GE(at, e.fromDeg) << e.aspect;
    EXPECT_LE(at, e.toDeg) << e.aspect;
    if (e.aspect < 2.0) {
      EXPECT_EQ(peaks, 1) << e.aspect;  // one peak below 60 degrees
    }
  }
}

}  // namespace
}  // namespace gale
