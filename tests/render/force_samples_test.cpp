// The force arrows of a step built from the simulation's own AeroSamples and AppliedForces: the
// drag/lift split follows the sample's relative wind, and the arrow is the force handed to the
// engine. References are worked out by hand below.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "gale/render/forces.h"

namespace gale::render {
namespace {

// Relative wind (3, 4, 0) m/s, |w| = 5: unit wind u = (0.6, 0.8, 0). The handed force is 10 N of
// drag along u, (6, 8, 0), plus lift perpendicular to it: 5 N along (-0.8, 0.6, 0) and 2 N
// along z, (-4, 3, 2), |lift| = sqrt(29) N. The unstabilised load differs on purpose.
struct HandStep {
  AppliedForce force;
  AeroSample sample;

  HandStep() {
    force.body = BodyId{2};
    force.force = Vec3(2.0, 11.0, 2.0);
    force.point = Vec3(1.0, -2.0, 0.5);
    sample.body = 2;
    sample.relativeWind = Vec3(3.0, 4.0, 0.0);
    sample.load.force = Vec3(40.0, 0.0, -7.0);
    sample.load.point = force.point;
  }
};

TEST(AeroForceSamples, SplitTheHandedForceAlongTheSampleRelativeWind) {
  const HandStep step;
  const std::vector<ForceSample> samples =
      aeroForceSamples(std::span(&step.force, 1), std::span(&step.sample, 1));
  ASSERT_EQ(samples.size(), 1u);
  EXPECT_EQ(samples[0].point, step.force.point);
  EXPECT_EQ(samples[0].force, step.force.force);  // the stabilised force, not the load
  ASSERT_TRUE(samples[0].relativeWind);
  EXPECT_EQ(*samples[0].relativeWind, step.sample.relativeWind);

  ForceArrowStyle style;
  style.metresPerNewton = 0.1;
  const std::vector<Arrow> arrows = forceArrows(samples, style);
  ASSERT_EQ(arrows.size(), 2u);
  const Arrow& drag = arrows[0];
  const Arrow& lift = arrows[1];
  EXPECT_EQ(drag.color, style.dragColor);
  EXPECT_EQ(lift.color, style.liftColor);
  EXPECT_EQ(drag.origin, step.force.point);
  EXPECT_EQ(lift.origin, step.force.point);
  // Drag: 10 N along +u, drawn 1 m long.
  const Vec3 u(0.6, 0.8, 0.0);
  EXPECT_NEAR(drag.vector.norm(), 1.0, 1e-12);
  EXPECT_NEAR(drag.vector.normalized().dot(u), 1.0, 1e-12);
  EXPECT_NEAR((drag.vector - Vec3(0.6, 0.8, 0.0)).norm(), 0.0, 1e-12);
  // Lift: perpendicular to the wind, sqrt(29) N, i.e. 0.1 sqrt(29) m.
  EXPECT_NEAR(lift.vector.dot(u), 0.0, 1e-12);
  EXPECT_NEAR(lift.vector.norm(), 0.1 * std::sqrt(29.0), 1e-12);
  EXPECT_NEAR((lift.vector - Vec3(-0.4, 0.3, 0.2)).norm(), 0.0, 1e-12);
  // The two add back to the whole force.
  EXPECT_NEAR((drag.vector + lift.vector - 0.1 * step.force.force).norm(), 0.0, 1e-12);
}

TEST(AeroForceSamples, WithoutRelativeWindTheForceIsOneArrow) {
  HandStep step;
  step.sample.relativeWind = Vec3::Zero();
  const std::vector<ForceSample> samples =
      aeroForceSamples(std::span(&step.force, 1), std::span(&step.sample, 1));
  ForceArrowStyle style;
  const std::vector<Arrow> arrows = forceArrows(samples, style);
  ASSERT_EQ(arrows.size(), 1u);
  EXPECT_EQ(arrows[0].color, style.forceColor);
  EXPECT_EQ(arrows[0].vector, step.force.force);
}

TEST(AeroForceSamples, RejectSamplesThatDoNotMatchTheForces) {
  HandStep step;
  EXPECT_THROW(aeroForceSamples(std::span(&step.force, 1), {}), std::invalid_argument);
  step.sample.body = 3;
  EXPECT_THROW(aeroForceSamples(std::span(&step.force, 1), std::span(&step.sample, 1)),
               std::invalid_argument);
  // A faulted simulation empties both: no arrows, no error.
  EXPECT_TRUE(aeroForceSamples({}, {}).empty());
}

TEST(CarryWithBodies, PointsMoveRigidlyWithTheirBodyVectorsStay) {
  BodyState before;
  before.position = Vec3(1.0, 0.0, 0.0);
  BodyState after = before;
  after.position = Vec3(1.0, 5.0, 0.0);
  after.orientation = Quat(Eigen::AngleAxisd(std::numbers::pi / 2.0, Vec3::UnitZ()));
  AppliedForce f;
  f.body = BodyId{0};
  f.point = Vec3(2.0, 0.0, 0.0);  // 1 m along the body's x axis
  ForceSample s;
  s.point = f.point;
  s.force = Vec3(0.0, 0.0, 9.0);
  s.relativeWind = Vec3(-2.0, 1.0, 0.0);
  carryWithBodies(std::span(&s, 1), std::span(&f, 1), std::span(&before, 1),
                  std::span(&after, 1));
  // Body x is world y after the quarter turn about z.
  EXPECT_NEAR((s.point - Vec3(1.0, 6.0, 0.0)).norm(), 0.0, 1e-12) << s.point.transpose();
  EXPECT_EQ(s.force, Vec3(0.0, 0.0, 9.0));
  EXPECT_EQ(*s.relativeWind, Vec3(-2.0, 1.0, 0.0));
  // A body outside the spans leaves its point where it is; a length mismatch throws.
  f.body = BodyId{3};
  carryWithBodies(std::span(&s, 1), std::span(&f, 1), std::span(&before, 1),
                  std::span(&after, 1));
  EXPECT_NEAR((s.point - Vec3(1.0, 6.0, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_THROW(carryWithBodies(std::span(&s, 1), {}, std::span(&before, 1), std::span(&after, 1)),
               std::invalid_argument);
}

}  // namespace
}  // namespace gale::render
