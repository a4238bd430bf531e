// Simulation's orchestration, checked with the fake engine recording what it is handed: where
// forces act, the relative wind including omega x r, exactly one step per call.

#include <functional>
#include <memory>

#include <gtest/gtest.h>

#include "gale/core/simulation.h"
#include "fake_backend.h"
#include "scene_builders.h"

namespace gale {
namespace {

using testing::FakeBackend;

// The fake engine holds every body still and records what it is handed.
constexpr testing::FakeOptions kRecording{.moves = false, .record = true};

TEST(Simulation, RelativeWindIncludesRotationAboutTheCom) {
  // Sphere centre 0.5 m above the COM, spinning about x at 4 rad/s, in still air: the centre
  // moves at omega x r = (0, -2, 0) m/s, so drag at the centre points along +y.
  Scene scene;
  BodySpec b = testing::sphereBody("s", 0.1, 1.0);
  b.comOffset = Vec3(0, 0, -0.5);
  b.angularVelocity = Vec3(4, 0, 0);
  b.aero.magnus = false;  // drag only: this test is about where V_rel is sampled
  scene.bodies.push_back(b);
  FakeBackend backend(kRecording);
  Simulation sim(scene, backend, {.stabilise = false});
  sim.step(0.01);
  ASSERT_EQ(backend.forces.size(), 1u);
  const AppliedForce& f = backend.forces[0];
  EXPECT_LT((f.point - Vec3::Zero()).norm(), 1e-15);  // the sphere centre, not the COM
  const AeroLoad expected = sphereDrag(Vec3(0, 2, 0), Vec3::Zero(), {0.1, {}}, Fluid::air());
  EXPECT_LT((f.force - expected.force).norm(), 1e-15);
  EXPECT_GT(f.force.y(), 0.0);
}

TEST(Simulation, WindIsAddedAndEachCallIsOneStep) {
  Scene scene;
  scene.world.wind.velocity = Vec3(5, 0, 0);
  BodySpec b = testing::sphereBody("s", 0.2, 3.0);
  b.linearVelocity = Vec3(1, 0, 0);
  scene.bodies.push_back(b);
  FakeBackend backend(kRecording);
  Simulation sim(scene, backend, {.stabilise = false});
  sim.step(0.02);
  sim.step(0.03);
  ASSERT_EQ(backend.stepSizes.size(), 2u);
  EXPECT_EQ(backend.stepSizes[0], 0.02);
  EXPECT_EQ(backend.stepSizes[1], 0.03);
  EXPECT_NEAR(sim.time(), 0.05, 1e-15);
  const AeroLoad expected = sphereDrag(Vec3(4, 0, 0), Vec3::Zero(), {0.2, {}}, Fluid::air());
  EXPECT_LT((backend.forces[0].force - expected.force).norm(), 1e-15);
}

// The scene's joints reach the stabiliser (AeroWorld::setJoints) and follow addJoint,
// removeJoint and removeBody; a joint between static bodies only is left out.
TEST(Simulation, JointsReachTheStabiliserAndFollowTheirChanges) {
  Scene scene;
  scene.world.wind.velocity = Vec3(20, 0, 0);
  scene.bodies.push_back(testing::sphereBody("light", 0.05, 0.002));
  BodySpec heavy = testing::sphereBody("heavy", 0.05, 0.5, Vec3(0.3, 0, 0));
  heavy.aero.kind = AeroKind::None;
  scene.bodies.push_back(heavy);
  BodySpec post = testing::sphereBody("post", 0.05, 1.0, Vec3(-1, 0, 0));
  post.isStatic = true;
  scene.bodies.push_back(post);
  JointSpec j;
  j.body1 = 0;
  j.body2 = 1;
  j.anchor = Vec3(0.15, 0, 0);
  scene.joints.push_back(j);
  const auto lightForce = [&](bool groups) {
    FakeBackend backend(kRecording);
    SimulationOptions options;
    options.jointGroups = groups;
    Simulation sim(scene, backend, options);
    EXPECT_EQ(sim.aero().jointCount(), 1u);
    sim.step(1.0 / 60.0);
    return backend.forces.at(0).force;
  };
  // Held to a 0.5 kg body, the 2 g sphere is handed nearly its whole drag; as if free, less.
  EXPECT_GT((lightForce(true) - lightForce(false)).norm(), 0.05 * lightForce(true).norm());

  FakeBackend backend;
  Simulation sim(scene, backend);
  JointSpec toPost;
  toPost.body1 = 2;  // static first: the dynamic body becomes the joint's first body
  toPost.body2 = 1;
  toPost.anchor = Vec3(-0.5, 0, 0);
  const JointId added = sim.addJoint(toPost);
  EXPECT_EQ(sim.aero().jointCount(), 2u);
  sim.step(1.0 / 60.0);
  sim.removeJoint(added);
  EXPECT_EQ(sim.aero().jointCount(), 1u);
  sim.removeBody(BodyId{1});  // takes the remaining joint with it
  EXPECT_EQ(sim.aero().jointCount(), 0u);
  sim.step(1.0 / 60.0);
}

TEST(Simulation, BodiesWithoutAerodynamicsGetNoForce) {
  Scene scene;
  BodySpec b = testing::sphereBody("s", 0.2, 3.0);
  b.aero.kind = AeroKind::None;
  b.linearVelocity = Vec3(10, 0, 0);
  scene.bodies.push_back(b);
  FakeBackend backend(kRecording);
  Simulation sim(scene, backend);
  sim.step(0.01);
  EXPECT_TRUE(backend.forces.empty());
}

TEST(Simulation, PlateUsesItsTwoLargestSizesAndActsAtTheCentreOfPressure) {
  // A 2 m (x) by 1 m (y) by 0.01 m (z) plate, wind along +x at a small angle from below.
  Scene scene;
  scene.bodies.push_back(testing::plateBody("plate", Vec3(2.0, 1.0, 0.01), 1.0));
  const double a = 0.05;
  scene.world.wind.velocity = 10.0 * Vec3(std::cos(a), 0.0, std::sin(a));
  FakeBackend backend(kRecording);
  Simulation sim(scene, backend, {.stabilise = false});
  sim.step(0.01);
  ASSERT_EQ(backend.forces.size(), 1u);
  FlatPlateParams p;
  p.sizeA = 2.0;
  p.sizeB = 1.0;
  const AeroLoad expected = flatPlate(scene.world.wind.velocity, Vec3::Zero(), Vec3::UnitZ(),
                                      Vec3::UnitX(), Vec3::UnitY(), p, Fluid::air());
  EXPECT_LT((backend.forces[0].force - expected.force).norm(), 1e-12);
  EXPECT_LT(backend.forces[0].point.x(), -0.4);  // near the quarter chord, upstream of the centre
  EXPECT_GT(backend.forces[0].force.z(), 0.0);   // lifts toward the side the air moves to
}

// A 0.2 kg sphere of radius 0.1 m at rest 100 m up, where the wind's only part is a 400 m/s
// updraft from `field`. The divergence bound adds the field twice: f (2 W + V0 + 10 + |g| 1 s)
// with f = 10, W = 400 m/s, V0 = 0 (docs/reliability.md, "Numerical faults"). Quadratic drag
// carries the sphere up towards 400 m/s (dv/dt = k (W - v)^2, k = rho Cd A / (2 m), about
// 0.04 / m): after 1 s it moves at over 300 m/s, faster than the bound of a wind without the
// field, 10 (10 + 9.81 (1 + t)) = 296 m/s at t = 1 s, so a bound that missed the field stops
// the run.
void updraftDoesNotTripTheGuard(const std::function<void(Wind&)>& field) {
  Scene scene;
  field(scene.world.wind);
  scene.bodies.push_back(testing::sphereBody("ball", 0.1, 0.2, Vec3(0, 0, 100)));
  FakeBackend backend;
  Simulation sim(scene, backend);
  const BodyId ball = backend.bodyId(0);
  EXPECT_NEAR(sim.divergenceBound(ball, 0.0).speed, 10.0 * (2.0 * 400.0 + 10.0 + 9.81), 1e-9);
  for (int k = 0; k < 60; ++k) sim.step(1.0 / 60.0);
  EXPECT_EQ(sim.fault(), nullptr);
  const double speed = sim.states()[ball.index].linearVelocity.norm();
  EXPECT_GT(speed, 10.0 * (10.0 + 9.81 * (1.0 + sim.time())));
  EXPECT_LT(speed, 400.0);
}

TEST(DivergenceGuard, CountsAThermal) {
  updraftDoesNotTripTheGuard(
      [](Wind& w) { w.thermals.push_back(Thermal{Vec3::Zero(), 50.0, 400.0}); });
}

TEST(DivergenceGuard, CountsAGriddedWind) {
  updraftDoesNotTripTheGuard([](Wind& w) {
    auto grid = std::make_shared<WindGrid>();
    grid->values = {Vec3(0, 0, 400)};  // one node: the same wind everywhere
    w.grid = grid;
  });
}

}  // namespace
}  // namespace gale
