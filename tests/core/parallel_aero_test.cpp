// The aerodynamic pass on several threads (AeroWorldSettings::threads) gives bitwise the same
// forces, samples and trajectories as on one: every body is computed on its own into its own
// slot, so the count of threads must not change a single bit. The reference is the
// single-threaded pass and, body by body, AeroWorld::computeForce (the one-body path).

#include <cstring>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <oneapi/tbb/global_control.h>

#include "fake_backend.h"
#include "gale/core/aero_world.h"
#include "gale/core/shape.h"
#include "gale/core/simulation.h"
#include "sanitized.h"

namespace gale {
namespace {

constexpr unsigned kThreadCounts[] = {1, 2, 3, 8};

// oneTBB runs no more threads than there are cores unless told: let it run 8 (oversubscribed on
// a small machine), so every count above is really used. Process-wide, for the whole program.
const tbb::global_control kAllowEight(tbb::global_control::max_allowed_parallelism, 8);

bool sameBits(const Vec3& a, const Vec3& b) { return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0; }

bool sameBits(const AppliedForce& a, const AppliedForce& b) {
  return a.body == b.body && sameBits(a.force, b.force) && sameBits(a.point, b.point) &&
         sameBits(a.torque, b.torque);
}

bool sameBits(const AeroSample& a, const AeroSample& b) {
  return a.body == b.body && sameBits(a.load.force, b.load.force) &&
         sameBits(a.load.point, b.load.point) && sameBits(a.load.torque, b.load.torque) &&
         std::memcmp(a.load.jacobian.data(), b.load.jacobian.data(), sizeof(double) * 9) == 0 &&
         sameBits(a.relativeWind, b.relativeWind);
}

bool sameBits(const BodyState& a, const BodyState& b) {
  return sameBits(a.position, b.position) && sameBits(a.com, b.com) &&
         std::memcmp(a.orientation.coeffs().data(), b.orientation.coeffs().data(),
                     sizeof(double) * 4) == 0 &&
         sameBits(a.linearVelocity, b.linearVelocity) &&
         sameBits(a.angularVelocity, b.angularVelocity);
}

// A varied but reproducible state for body i: spread out, moving, turned and spinning.
BodyState stateOf(std::size_t i) {
  const double x = static_cast<double>(i);
  BodyState s;
  s.position = Vec3(0.37 * x, std::sin(x), 1.0 + 0.01 * x);
  s.com = s.position;
  s.orientation = Quat(Eigen::AngleAxisd(0.1 * x, Vec3(std::cos(x), 1.0, 0.3 * x).normalized()));
  s.linearVelocity = Vec3(3.0 * std::sin(0.7 * x), 2.0 * std::cos(x), -1.0 - std::sin(1.3 * x));
  s.angularVelocity = Vec3(std::sin(x), 20.0 * std::cos(0.3 * x), 2.0);
  return s;
}

// Spheres (at the COM and off it), cylinders and plates: several parallel units of each kind,
// with counts that are not multiples of the unit sizes.
AeroWorld mixedWorld(const Wind& wind, std::vector<AeroBodyId>* ids = nullptr) {
  AeroWorld world;
  world.setWind(wind);
  const auto add = [&](std::size_t body, const AeroBodyDesc& d) {
    const AeroBodyId id = world.add(BodyId{static_cast<std::uint32_t>(body)}, d);
    if (ids) ids->push_back(id);
  };
  std::size_t body = 0;
  for (int i = 0; i < 1100; ++i, ++body) {
    AeroBodyDesc d;
    SphereAero sphere;
    sphere.params.radius = 0.05 + 0.001 * (i % 7);
    d.primitive = sphere;
    d.mass = 0.01 + 0.001 * (i % 5);
    d.inertia = Mat3::Identity() * 1e-5;
    if (i % 9 == 0) d.center = Vec3(0.01, 0.0, 0.0);
    add(body, d);
  }
  for (int i = 0; i < 150; ++i, ++body) {
    AeroBodyDesc d;
    CylinderAero c;
    c.params.radius = 0.03;
    c.params.length = 0.4;
    c.alongSpin = i % 2 == 0;
    d.primitive = c;
    d.mass = 0.2;
    d.inertia = Mat3::Identity() * 1e-3;
    add(body, d);
  }
  for (int i = 0; i < 61; ++i, ++body) {
    AeroBodyDesc d;
    PlateAero p;
    p.params.sizeA = 0.3;
    p.params.sizeB = 0.2;
    d.primitive = p;
    d.mass = 0.05;
    d.inertia = Vec3(2e-4, 4e-4, 6e-4).asDiagonal();
    d.center = Vec3(0.0, 0.02, 0.0);
    add(body, d);
  }
  return world;
}

std::vector<BodyState> statesFor(const AeroWorld& world) {
  std::vector<BodyState> states(world.size());
  for (std::size_t i = 0; i < states.size(); ++i) states[i] = stateOf(i);
  return states;
}

Wind turbulentWind() {
  Wind wind;
  wind.velocity = Vec3(8.0, 2.0, 0.0);
  wind.shear.profile = WindShear::Profile::PowerLaw;
  wind.gusts.push_back(Gust{0.1, 1.0, Vec3(3.0, 0.0, 1.0)});
  TurbulenceSettings turbulence;
  turbulence.intensity = 1.5;
  turbulence.lengthScale = 20.0;
  wind.turbulence = turbulence;
  return wind;
}

Wind uniformWind() {
  Wind wind;
  wind.velocity = Vec3(6.0, -1.0, 0.5);
  return wind;
}

void expectSameForAnyThreadCount(const Wind& wind) {
  AeroWorld reference = mixedWorld(wind);
  const std::vector<BodyState> states = statesFor(reference);
  std::vector<AppliedForce> expected;
  std::vector<AeroSample> expectedSamples;
  const double t = 0.4, dt = 1.0 / 60.0;
  reference.computeForces(states, t, dt, expected, &expectedSamples);
  ASSERT_EQ(expected.size(), states.size());
  for (unsigned n : kThreadCounts) {
    AeroWorld world = mixedWorld(wind);
    world.setThreads(n);
    EXPECT_EQ(world.threads(), n);
    std::vector<AppliedForce> forces;
    std::vector<AeroSample> samples;
    // Twice: the second call reuses the arena, the buffers and the workers' wind caches.
    for (int call = 0; call < 2; ++call) {
      world.computeForces(states, t, dt, forces, &samples);
      ASSERT_EQ(forces.size(), expected.size());
      std::size_t mismatches = 0;
      for (std::size_t i = 0; i < forces.size(); ++i)
        mismatches += !sameBits(forces[i], expected[i]) || !sameBits(samples[i], expectedSamples[i]);
      EXPECT_EQ(mismatches, 0u) << n << " threads, call " << call;
    }
  }
}

TEST(ParallelAeroWorld, UniformWindForcesAreBitwiseTheSameForAnyThreadCount) {
  expectSameForAnyThreadCount(uniformWind());
}

TEST(ParallelAeroWorld, TurbulentShearedGustyWindForcesAreBitwiseTheSameForAnyThreadCount) {
  expectSameForAnyThreadCount(turbulentWind());
}

// Each body's force is the one the one-body path gives for its state alone.
TEST(ParallelAeroWorld, EachForceIsTheBodysOwnComputation) {
  std::vector<AeroBodyId> ids;
  AeroWorld world = mixedWorld(uniformWind(), &ids);
  world.setThreads(3);
  const std::vector<BodyState> states = statesFor(world);
  std::vector<AppliedForce> forces;
  world.computeForces(states, 0.2, 1.0 / 60.0, forces);
  std::size_t mismatches = 0;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    AppliedForce alone = world.computeForce(ids[i], states[i], 0.2, 1.0 / 60.0);
    mismatches += !sameBits(alone, forces[i]);
  }
  EXPECT_EQ(mismatches, 0u);
}

TEST(ParallelAeroWorld, ThreadCountIsResolvedAndCopied) {
  AeroWorld world;
  EXPECT_EQ(world.threads(), 1u);
  world.setThreads(0);
  EXPECT_EQ(world.threads(), 8u);  // kAllowEight
  EXPECT_EQ(world.settings().threads, 0u);
  world.setThreads(5);
  const AeroWorld copy = world;
  EXPECT_EQ(copy.threads(), 5u);
  world.setThreads(1);
  EXPECT_EQ(world.threads(), 1u);
  EXPECT_EQ(copy.threads(), 5u);
  AeroWorldSettings settings;
  settings.threads = 4;
  const AeroWorld fromSettings(settings);
  EXPECT_EQ(fromSettings.threads(), 4u);
  world.setThreads(50);
  EXPECT_EQ(world.threads(), 8u);  // never more than oneTBB runs
}

// A state index outside the span throws the same error on any thread count: the first bad body
// in output order, not whichever worker found one first.
TEST(ParallelAeroWorld, AnOutOfRangeStateThrowsTheSameErrorOnAnyThreadCount) {
  const auto message = [](unsigned threads) {
    AeroWorld world = mixedWorld(uniformWind());
    world.setThreads(threads);
    // Two bodies read states past the end: one sphere late in the spheres, one plate.
    const std::vector<BodyState> all = statesFor(world);
    const std::vector<BodyState> states(all.begin(), all.end() - 30);
    AeroBodyDesc sphere;
    world.add(BodyId{static_cast<std::uint32_t>(all.size() + 7)}, sphere);
    std::vector<AppliedForce> forces;
    try {
      world.computeForces(states, 0.0, 1.0 / 60.0, forces);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string expected = message(1);
  EXPECT_NE(expected, "no error");
  EXPECT_NE(expected.find("reads state"), std::string::npos) << expected;
  for (unsigned n : kThreadCounts) EXPECT_EQ(message(n), expected) << n << " threads";
}

// Whole trajectories (the fake engine integrating the forces) are bitwise the same.
TEST(ParallelAeroWorld, SimulationTrajectoriesAreBitwiseTheSameForAnyThreadCount) {
  Scene scene;
  scene.world.wind = turbulentWind();
  for (int i = 0; i < 700; ++i) {
    BodySpec b;
    b.name = "b" + std::to_string(i);
    const bool plate = i % 10 == 3;
    b.shape.type = plate ? ShapeType::Box : ShapeType::Sphere;
    b.shape.radius = 0.05;
    b.shape.size = Vec3(0.3, 0.2, 0.005);
    b.mass = plate ? 0.03 : 0.01;
    b.inertia = shapeCentroidalInertia(b.shape, b.mass);
    b.aero.kind = plate ? AeroKind::FlatPlate : (i % 7 == 0 ? AeroKind::Cylinder : AeroKind::Sphere);
    const BodyState s = stateOf(static_cast<std::size_t>(i));
    b.position = s.position + Vec3(0.0, 0.0, 20.0);
    b.orientation = s.orientation;
    b.linearVelocity = s.linearVelocity;
    b.angularVelocity = s.angularVelocity;
    scene.bodies.push_back(b);
  }
  const auto run = [&](unsigned threads) {
    testing::FakeBackend backend;
    SimulationOptions options;
    options.threads = threads;
    Simulation sim(scene, backend, options);
    // 1 s; 0.25 s in the sanitizer build (tests/support/sanitized.h), still bitwise the same.
    const int steps = testing::unlessSanitized(60, 15);
    for (int k = 0; k < steps; ++k) sim.step(1.0 / 60.0);
    return std::vector<BodyState>(sim.states().begin(), sim.states().end());
  };
  const std::vector<BodyState> expected = run(1);
  // The bodies moved: the comparison is of trajectories, not of initial states.
  ASSERT_GT((expected[0].position - (stateOf(0).position + Vec3(0, 0, 20))).norm(), 0.1);
  for (unsigned n : kThreadCounts) {
    const std::vector<BodyState> states = run(n);
    ASSERT_EQ(states.size(), expected.size());
    std::size_t mismatches = 0;
    for (std::size_t i = 0; i < states.size(); ++i) mismatches += !sameBits(states[i], expected[i]);
    EXPECT_EQ(mismatches, 0u) << n << " threads";
  }
}

}  // namespace
}  // namespace gale
