// Numerical faults: Simulation::step stops on a NaN or an infinity in an aerodynamic force (before
// the engine sees it) or in a state read back, and reports body, step, time and the last finite
// state. Provoked with the fake engine turning a state into NaN, and with a wind so
// strong that the drag overflows.

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "gale/core/numerical_fault.h"
#include "gale/core/simulation.h"
#include "fake_backend.h"
#include "scene_builders.h"

namespace gale {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using testing::FakeBackend;
using testing::FakeOptions;

// The fake engine moves every body at its velocity: no gravity, and the forces it is handed are
// counted but move nothing.
Scene driftingScene() {
  Scene scene;
  scene.world.gravity = Vec3::Zero();
  return scene;
}
constexpr FakeOptions kDrifting{.applyForces = false};

BodySpec sphere(const std::string& name, const Vec3& position, const Vec3& velocity) {
  return testing::sphereBody(name, 0.1, 0.5, position, velocity);
}

TEST(NumericalFault, NonFiniteStateStopsWithTheLastFiniteState) {
  Scene scene = driftingScene();
  scene.bodies.push_back(sphere("A", Vec3(0, 0, 1), Vec3(1, 0, 0)));
  scene.bodies.push_back(sphere("B", Vec3(0, 2, 1), Vec3(0, 0, 2)));
  FakeBackend backend({.applyForces = false, .nonFiniteFromStep = 4, .nonFiniteBody = 1});
  Simulation sim(scene, backend);
  const double dt = 0.25;
  for (int k = 0; k < 3; ++k) sim.step(dt);
  const BodyState before = sim.states()[1];
  try {
    sim.step(dt);
    FAIL() << "a NaN angular velocity did not stop the simulation";
  } catch (const NumericalFaultError& e) {
    const NumericalFault& f = e.fault();
    EXPECT_EQ(f.body, 1u);
    EXPECT_EQ(f.bodyName, "B");
    EXPECT_EQ(f.step, 4u);
    EXPECT_DOUBLE_EQ(f.time, 0.75);
    EXPECT_DOUBLE_EQ(f.dt, dt);
    EXPECT_EQ(f.quantity, FaultQuantity::AngularVelocity);
    EXPECT_TRUE(std::isnan(f.value[1]));
    EXPECT_TRUE(isFinite(f.lastFinite));
    EXPECT_EQ(f.lastFinite.com, before.com);
    EXPECT_EQ(f.lastFinite.linearVelocity, before.linearVelocity);
    const std::string m = e.what();
    EXPECT_EQ(m, f.message());
    for (const char* part :
         {"numerical fault in step 4 (t = 0.75 s to 1 s)",
          "the engine returned a non-finite angular velocity (rad/s) for body 'B' (index 1): "
          "(0, nan, 0)",
          "last finite state at t = 0.75 s", "position (0, 2, 2.5) m", "velocity (0, 0, 2) m/s"})
      EXPECT_NE(m.find(part), std::string::npos) << part << " missing from: " << m;
  }
  // The simulation still shows the last finite step, and refuses to go on.
  EXPECT_EQ(sim.stepCount(), 3u);
  EXPECT_DOUBLE_EQ(sim.time(), 0.75);
  for (const BodyState& s : sim.states()) EXPECT_TRUE(isFinite(s));
  ASSERT_NE(sim.fault(), nullptr);
  EXPECT_EQ(sim.fault()->step, 4u);
  EXPECT_THROW(sim.step(dt), std::logic_error);
  EXPECT_EQ(backend.steps, 4);
}

TEST(NumericalFault, OverflowingDragNeverReachesTheEngine) {
  // At 1e300 m/s the dynamic pressure rho V^2 / 2 overflows to infinity.
  Scene scene = driftingScene();
  scene.bodies.push_back(sphere("Calm", Vec3(0, 0, 1), Vec3::Zero()));
  scene.bodies.push_back(sphere("Storm", Vec3(5, 0, 1), Vec3::Zero()));
  scene.bodies[0].aero.kind = AeroKind::None;
  scene.world.wind.velocity = Vec3(1e300, 0, 0);
  for (const bool stabilise : {true, false}) {
    FakeBackend backend(kDrifting);
    Simulation sim(scene, backend, {.stabilise = stabilise});
    try {
      sim.step(0.01);
      FAIL() << "an infinite drag did not stop the simulation";
    } catch (const NumericalFaultError& e) {
      const NumericalFault& f = e.fault();
      EXPECT_EQ(f.body, 1u);
      EXPECT_EQ(f.bodyName, "Storm");
      EXPECT_EQ(f.step, 1u);
      EXPECT_EQ(f.time, 0.0);
      EXPECT_EQ(f.quantity, FaultQuantity::AeroForce);
      EXPECT_FALSE(std::isfinite(f.value[0]) && std::isfinite(f.value[1]) &&
                   std::isfinite(f.value[2]));
      EXPECT_EQ(f.lastFinite.com, Vec3(5, 0, 1));
      EXPECT_NE(std::string(e.what()).find("the aerodynamic force (N) on body 'Storm' (index 1) is "
                                           "not finite"),
                std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("the engine was not stepped"), std::string::npos);
    }
    EXPECT_EQ(backend.forceBatches, 0) << "the engine was handed forces";
    EXPECT_EQ(backend.steps, 0) << "the engine was stepped";
    EXPECT_TRUE(sim.lastAeroForces().empty());
    EXPECT_EQ(sim.stepCount(), 0u);
  }
}

TEST(NumericalFault, FiniteRunsAreUntouched) {
  Scene scene = driftingScene();
  scene.world.wind.velocity = Vec3(3, 0, 0);
  scene.bodies.push_back(sphere("A", Vec3(0, 0, 1), Vec3(1, 0, 0)));
  FakeBackend backend(kDrifting);
  Simulation sim(scene, backend);
  for (int k = 0; k < 100; ++k) sim.step(0.01);
  EXPECT_EQ(sim.fault(), nullptr);
  EXPECT_EQ(sim.stepCount(), 100u);
  EXPECT_EQ(backend.forcesSeen, 100u);
  EXPECT_NEAR(sim.states()[0].com.x(), 1.0, 1e-12);
}

TEST(NumericalFault, IsFiniteChecksEveryComponent) {
  BodyState s;
  EXPECT_TRUE(isFinite(s));
  for (int q = 0; q < 5; ++q) {
    BodyState bad;
    switch (q) {
      case 0: bad.position.z() = kNaN; break;
      case 1: bad.orientation.w() = std::numeric_limits<double>::infinity(); break;
      case 2: bad.com.x() = kNaN; break;
      case 3: bad.linearVelocity.y() = -std::numeric_limits<double>::infinity(); break;
      default: bad.angularVelocity.x() = kNaN; break;
    }
    EXPECT_FALSE(isFinite(bad)) << q;
  }
}

}  // namespace
}  // namespace gale
