// The aerodynamic pass over many bodies at once (AeroWorld), engine-free: ns per body.

#include <cstddef>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "gale/core/aero_world.h"
#include "gale/core/scene.h"
#include "particle_scene.h"

namespace gale::bench {
namespace {

// States of the particle scene with varied velocities and spins (as if blown about).
std::vector<BodyState> variedStates(const Scene& scene) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<BodyState> states(scene.bodies.size());
  for (std::size_t i = 0; i < states.size(); ++i) {
    BodyState& s = states[i];
    s.position = scene.bodies[i].position;
    s.orientation = Quat(Eigen::AngleAxisd(3.0 * u(rng), Vec3(u(rng), u(rng), 1.0).normalized()));
    s.com = s.position + s.orientation * scene.bodies[i].comOffset;
    s.linearVelocity = Vec3(2.5 + 2.5 * u(rng), u(rng), u(rng));
    s.angularVelocity = Vec3(u(rng), u(rng), u(rng)) * 50.0;
  }
  return states;
}

// N flat plates (20 x 30 x 0.5 cm cards) instead of spheres.
Scene plateScene(std::size_t n) {
  Scene scene = particleScene(n, true);
  for (BodySpec& b : scene.bodies) {
    b.shape = Shape{};
    b.shape.type = ShapeType::Box;
    b.shape.size = Vec3(0.2, 0.3, 0.005);
    b.shape.center = Vec3(0.0, 0.0, 0.0025);
    b.comOffset = b.shape.center;
    b.inertia = shapeCentroidalInertia(b.shape, b.mass);
    b.aero.kind = AeroKind::FlatPlate;
  }
  return scene;
}

// AeroWorld::computeForces, the whole aero pass of a step: evaluate plus (when stabilising) the
// linearly implicit correction. Args: N, stabilise (0/1), primitive (0 sphere, 1 plate).
void BM_AeroForces(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const bool stabilise = state.range(1) != 0;
  const Scene scene = state.range(2) == 0 ? particleScene(n, true) : plateScene(n);
  const AeroWorld world = makeAeroWorld(scene, stabilise);
  const std::vector<BodyState> states = variedStates(scene);
  std::vector<AeroSample> samples;
  std::vector<AppliedForce> forces;
  samples.reserve(world.size());
  forces.reserve(world.size());
  double t = 0.0;
  for (auto _ : state) {
    world.computeForces(states, t, 1.0 / 60.0, forces, &samples);
    benchmark::DoNotOptimize(forces.data());
    benchmark::ClobberMemory();
    t += 1.0 / 60.0;
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
  state.counters["ns_per_body"] = benchmark::Counter(
      static_cast<double>(n) * static_cast<double>(state.iterations()) * 1e-9,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_AeroForces)
    ->ArgNames({"n", "stabilise", "plate"})
    ->Args({100, 0, 0})
    ->Args({1000, 0, 0})
    ->Args({10000, 0, 0})
    ->Args({10000, 1, 0})
    ->Args({1000, 0, 1})
    ->Args({1000, 1, 1})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace gale::bench
