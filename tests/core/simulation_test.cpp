// Simulation's orchestration, checked with a recording backend (no engine needed): where forces
// act, the relative wind including omega x r, exactly one step per call.

#include <vector>

#include <gtest/gtest.h>

#include "gale/core/simulation.h"

namespace gale {
namespace {

// A backend that keeps states fixed and records what it is handed.
class RecordingBackend final : public Backend {
 public:
  std::vector<BodyDesc> bodies;
  std::vector<AppliedForce> forces;
  std::vector<double> steps;

 private:
  std::string_view doName() const override { return "recording"; }
  BackendCapabilities doCapabilities() const override { return {}; }
  void doSetGravity(const Vec3&) override {}
  void doSetGround(const GroundDesc&) override {}
  void doCreateBody(const BodyDesc& d, std::uint32_t slot) override { storeAt(bodies, slot, d); }
  void doRemoveBody(std::uint32_t) override {}
  void doSetBodyState(std::uint32_t slot, const BodyState& s) override {
    BodyDesc& d = bodies[slot];
    d.position = s.position;
    d.orientation = s.orientation;
    d.linearVelocity = s.linearVelocity;
    d.angularVelocity = s.angularVelocity;
  }
  void doCreateBallJoint(BodyId, BodyId, const Vec3&, std::uint32_t) override {}
  void doRemoveJoint(std::uint32_t) override {}
  void doAddForces(std::span<const AppliedForce> f) override {
    forces.insert(forces.end(), f.begin(), f.end());
  }
  void doStep(double dt) override { steps.push_back(dt); }
  BodyState doState(BodyId id) const override {
    const BodyDesc& d = bodies[id.index];
    return {d.position, d.orientation, d.position + d.orientation * d.comOffset, d.linearVelocity,
            d.angularVelocity};
  }
  void doReadStates(std::span<BodyState> out) const override {
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = doState(BodyId{std::uint32_t(i)});
  }
};

BodySpec sphereBody(double radius, double mass) {
  BodySpec b;
  b.name = "s";
  b.shape.type = ShapeType::Sphere;
  b.shape.radius = radius;
  b.mass = mass;
  b.inertia = shapeCentroidalInertia(b.shape, mass);
  b.aero.kind = AeroKind::Sphere;
  return b;
}

TEST(Simulation, RelativeWindIncludesRotationAboutTheCom) {
  // Sphere centre 0.5 m above the COM, spinning about x at 4 rad/s, in still air: the centre
  // moves at omega x r = (0, -2, 0) m/s, so drag at the centre points along +y.
  Scene scene;
  BodySpec b = sphereBody(0.1, 1.0);
  b.comOffset = Vec3(0, 0, -0.5);
  b.angularVelocity = Vec3(4, 0, 0);
  b.aero.magnus = false;  // drag only: this test is about where V_rel is sampled
  scene.bodies.push_back(b);
  RecordingBackend backend;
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
  BodySpec b = sphereBody(0.2, 3.0);
  b.linearVelocity = Vec3(1, 0, 0);
  scene.bodies.push_back(b);
  RecordingBackend backend;
  Simulation sim(scene, backend, {.stabilise = false});
  sim.step(0.02);
  sim.step(0.03);
  ASSERT_EQ(backend.steps.size(), 2u);
  EXPECT_EQ(backend.steps[0], 0.02);
  EXPECT_EQ(backend.steps[1], 0.03);
  EXPECT_NEAR(sim.time(), 0.05, 1e-15);
  const AeroLoad expected = sphereDrag(Vec3(4, 0, 0), Vec3::Zero(), {0.2, {}}, Fluid::air());
  EXPECT_LT((backend.forces[0].force - expected.force).norm(), 1e-15);
}

TEST(Simulation, BodiesWithoutAerodynamicsGetNoForce) {
  Scene scene;
  BodySpec b = sphereBody(0.2, 3.0);
  b.aero.kind = AeroKind::None;
  b.linearVelocity = Vec3(10, 0, 0);
  scene.bodies.push_back(b);
  RecordingBackend backend;
  Simulation sim(scene, backend);
  sim.step(0.01);
  EXPECT_TRUE(backend.forces.empty());
}

TEST(Simulation, PlateUsesItsTwoLargestSizesAndActsAtTheCentreOfPressure) {
  // A 2 m (x) by 1 m (y) by 0.01 m (z) plate, wind along +x at a small angle from below.
  Scene scene;
  BodySpec b;
  b.name = "plate";
  b.shape.type = ShapeType::Box;
  b.shape.size = Vec3(2.0, 1.0, 0.01);
  b.mass = 1.0;
  b.inertia = shapeCentroidalInertia(b.shape, 1.0);
  b.aero.kind = AeroKind::FlatPlate;
  scene.bodies.push_back(b);
  const double a = 0.05;
  scene.world.wind.velocity = 10.0 * Vec3(std::cos(a), 0.0, std::sin(a));
  RecordingBackend backend;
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

}  // namespace
}  // namespace gale
