// Numerical faults: Simulation::step stops on a NaN or an infinity in an aerodynamic force (before
// the engine sees it) or in a state read back, and reports body, step, time and the last finite
// state. Provoked with a test double engine that turns a state into NaN, and with a wind so
// strong that the drag overflows.

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gale/core/numerical_fault.h"
#include "gale/core/simulation.h"

namespace gale {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Moves every body at its velocity (no gravity), counts steps and forces, and from step
// `poisonStep` on reports body `poisonBody` with a NaN angular velocity.
class PoisonBackend final : public Backend {
 public:
  std::vector<BodyState> states;
  int steps = 0;
  int forceBatches = 0;
  std::size_t forcesSeen = 0;
  int poisonStep = 1 << 30;
  std::size_t poisonBody = 0;

 private:
  std::string_view doName() const override { return "poison"; }
  BackendCapabilities doCapabilities() const override { return {}; }
  void doSetGravity(const Vec3&) override {}
  void doSetGround(const GroundDesc&) override {}
  void doCreateBody(const BodyDesc& d, std::uint32_t slot) override {
    storeAt(states, slot,
            BodyState{d.position, d.orientation, d.position + d.orientation * d.comOffset,
                      d.linearVelocity, d.angularVelocity});
  }
  void doRemoveBody(std::uint32_t) override {}
  void doSetBodyState(std::uint32_t slot, const BodyState& s) override { states[slot] = s; }
  void doCreateBallJoint(BodyId, BodyId, const Vec3&, std::uint32_t) override {}
  void doRemoveJoint(std::uint32_t) override {}
  void doAddForces(std::span<const AppliedForce> f) override {
    ++forceBatches;
    forcesSeen += f.size();
  }
  void doStep(double dt) override {
    ++steps;
    for (BodyState& s : states) {
      s.position += dt * s.linearVelocity;
      s.com += dt * s.linearVelocity;
    }
    if (steps >= poisonStep) states[poisonBody].angularVelocity.y() = kNaN;
  }
  BodyState doState(BodyId id) const override { return states[id.index]; }
  void doReadStates(std::span<BodyState> out) const override {
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = states[i];
  }
};

BodySpec sphere(const std::string& name, const Vec3& position, const Vec3& velocity) {
  BodySpec b;
  b.name = name;
  b.shape.type = ShapeType::Sphere;
  b.shape.radius = 0.1;
  b.mass = 0.5;
  b.inertia = shapeCentroidalInertia(b.shape, b.mass);
  b.aero.kind = AeroKind::Sphere;
  b.position = position;
  b.linearVelocity = velocity;
  return b;
}

TEST(NumericalFault, NonFiniteStateStopsWithTheLastFiniteState) {
  Scene scene;
  scene.bodies.push_back(sphere("A", Vec3(0, 0, 1), Vec3(1, 0, 0)));
  scene.bodies.push_back(sphere("B", Vec3(0, 2, 1), Vec3(0, 0, 2)));
  PoisonBackend backend;
  backend.poisonStep = 4;
  backend.poisonBody = 1;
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
  Scene scene;
  scene.bodies.push_back(sphere("Calm", Vec3(0, 0, 1), Vec3::Zero()));
  scene.bodies.push_back(sphere("Storm", Vec3(5, 0, 1), Vec3::Zero()));
  scene.bodies[0].aero.kind = AeroKind::None;
  scene.world.wind.velocity = Vec3(1e300, 0, 0);
  for (const bool stabilise : {true, false}) {
    PoisonBackend backend;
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
  Scene scene;
  scene.world.wind.velocity = Vec3(3, 0, 0);
  scene.bodies.push_back(sphere("A", Vec3(0, 0, 1), Vec3(1, 0, 0)));
  PoisonBackend backend;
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
