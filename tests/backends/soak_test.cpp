// Long runs: scenes/banner.scene and scenes/particles.scene for many steps on every compiled
// backend, with no non-finite value (Simulation stops on one: docs/reliability.md, "Numerical
// faults"), no body through the ground, and the total energy under a stated bound.
//
// GALE_SOAK_STEPS sets the number of steps of 1/60 s (default 1000, 16.7 s simulated, for CI);
// the long soak of docs/reliability.md ("Long runs (soak)") runs this program with
// GALE_SOAK_STEPS=100000. Every 10 000 steps a progress line goes to standard output.
//
// Energy bound. E = sum over dynamic bodies of kinetic (translation and rotation) plus potential
// energy m g (z - ground), J. Gravity's work is already in E; the wind is the only source. Drag
// pulls a body toward the local wind velocity, not past it, so the wind alone gives a body at
// most about the kinetic energy of moving with the wind; lift on plates, gusts and turbulence can
// push beyond that and raise bodies. The bound allows every body the kinetic energy of twice the
// fastest wind seen at any body during the run, and as much again as height:
//   E(t) <= E(0) + sum_i m_i (2 V_max)^2.
// An unstable run, whose energy grows with every oscillation, soon crosses it.

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <tuple>

#include <gtest/gtest.h>

#include "gale/core/simulation.h"
#include "gale/loaders/scene_loader.h"
#include "gale/backends/registry.h"

namespace gale {
namespace {

constexpr double kDt = 1.0 / 60.0;  // s
// A body's COM more than this far (m) below the ground has gone through it.
constexpr double kBelowGround = 0.5;

long soakSteps() {
  if (const char* env = std::getenv("GALE_SOAK_STEPS")) {
    char* end = nullptr;
    const long n = std::strtol(env, &end, 10);
    if (end != env && *end == '\0' && n > 0) return n;
  }
  return 1000;
}

constexpr long kProgressEvery = 10000;

double energy(const Scene& scene, std::span<const BodyState> states, double groundZ) {
  double e = 0.0;
  for (std::size_t i = 0; i < scene.bodies.size(); ++i) {
    const BodySpec& b = scene.bodies[i];
    if (b.isStatic) continue;
    const BodyState& s = states[i];
    const Mat3 r = s.orientation.normalized().toRotationMatrix();
    const Mat3 inertia = r * b.inertia * r.transpose();
    e += 0.5 * b.mass * s.linearVelocity.squaredNorm() +
         0.5 * s.angularVelocity.dot(inertia * s.angularVelocity) -
         b.mass * scene.world.gravity.dot(s.com - Vec3(0.0, 0.0, groundZ));
  }
  return e;
}

class Soak : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(Soak, StaysFiniteAboveGroundAndWithinTheEnergyBound) {
  const auto& [sceneName, backendName] = GetParam();
  const Scene scene =
      loadSceneFile(std::string(GALE_SOURCE_DIR) + "/scenes/" + sceneName + ".scene").scene;
  const double groundZ = scene.world.ground ? scene.world.ground->height : 0.0;
  const Wind wind = scene.world.wind;  // sampled at the bodies, apart from the run's own copy
  double movingMass = 0.0;
  for (const BodySpec& b : scene.bodies)
    if (!b.isStatic) movingMass += b.mass;

  auto backend = createBackend(backendName);
  Simulation sim(scene, *backend);
  const double e0 = energy(scene, sim.states(), groundZ);
  double fastestWind = 0.0;  // m/s
  double highestEnergy = e0, lowestZ = 1e300;
  long highestAt = 0;
  const long steps = soakSteps();
  const auto report = [&](long k) {
    std::printf("soak %s on %s: step %ld (t = %.1f s): energy %.6g J, highest %.6g J at step "
                "%ld, bound %.6g J, lowest COM z %.4g m\n",
                sceneName.c_str(), backendName.c_str(), k, sim.time(),
                energy(scene, sim.states(), groundZ), highestEnergy, highestAt,
                e0 + movingMass * 4.0 * fastestWind * fastestWind, lowestZ);
    std::fflush(stdout);
  };
  for (long k = 1; k <= steps; ++k) {
    for (const BodyState& s : sim.states())
      fastestWind = std::max(fastestWind, wind.at(s.com, sim.time()).norm());
    try {
      sim.step(kDt);
    } catch (const NumericalFaultError& e) {
      FAIL() << sceneName << " on " << backendName << ": " << e.what();
    }
    const double e = energy(scene, sim.states(), groundZ);
    const double bound = e0 + movingMass * 4.0 * fastestWind * fastestWind;
    if (e > highestEnergy) {
      highestEnergy = e;
      highestAt = k;
    }
    ASSERT_LE(e, bound) << sceneName << " on " << backendName << " at step " << k << " (t = "
                        << sim.time() << " s): energy " << e << " J, initial " << e0
                        << " J, fastest wind " << fastestWind << " m/s";
    for (std::size_t i = 0; i < scene.bodies.size(); ++i) {
      if (scene.bodies[i].isStatic) continue;
      const double z = sim.states()[i].com.z();
      lowestZ = std::min(lowestZ, z);
      if (scene.world.ground) {
        ASSERT_GE(z, groundZ - kBelowGround)
            << scene.bodies[i].name << " went through the ground at step " << k;
      }
    }
    if (k % kProgressEvery == 0 && k != steps) report(k);
  }
  const double bound = e0 + movingMass * 4.0 * fastestWind * fastestWind;
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf("soak %s on %s: %ld steps (%.1f s simulated); energy initial %.6g J, highest "
              "%.6g J at step %ld, final %.6g J, bound %.6g J (fastest wind %.3g m/s, moving "
              "mass %.4g kg); lowest COM z %.4g m; peak RSS %ld MiB\n",
              sceneName.c_str(), backendName.c_str(), steps, sim.time(), e0, highestEnergy,
              highestAt, energy(scene, sim.states(), groundZ), bound, fastestWind, movingMass,
              lowestZ, usage.ru_maxrss / 1024);
  RecordProperty("steps", std::to_string(steps));
  RecordProperty("highest_energy_J", std::to_string(highestEnergy));
  RecordProperty("energy_bound_J", std::to_string(bound));
}

INSTANTIATE_TEST_SUITE_P(Scenes, Soak,
                         ::testing::Combine(::testing::Values("banner", "particles"),
                                            ::testing::ValuesIn(availableBackends())),
                         [](const auto& param) {
                           return std::get<0>(param.param) + "_" + std::get<1>(param.param);
                         });

}  // namespace
}  // namespace gale
