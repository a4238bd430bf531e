// Trajectories on every compiled engine are bitwise the same whatever the number of threads of
// the aerodynamic pass (SimulationOptions::threads): the forces handed to the engine are, so the
// engine computes the same steps. Free bodies (no contacts, no joints) in a turbulent, sheared,
// gusty wind, so the only thing that varies between the runs is the thread count.

#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <oneapi/tbb/global_control.h>

#include "gale/backends/registry.h"
#include "gale/core/simulation.h"
#include "sanitized.h"
#include "scene_builders.h"

namespace gale {
namespace {

// Let oneTBB run 8 threads even on a small machine, so that each count below is really used.
const tbb::global_control kAllowEight(tbb::global_control::max_allowed_parallelism, 8);

bool sameBits(const BodyState& a, const BodyState& b) {
  const auto same = [](const double* x, const double* y, int n) {
    return std::memcmp(x, y, sizeof(double) * static_cast<std::size_t>(n)) == 0;
  };
  return same(a.position.data(), b.position.data(), 3) && same(a.com.data(), b.com.data(), 3) &&
         same(a.orientation.coeffs().data(), b.orientation.coeffs().data(), 4) &&
         same(a.linearVelocity.data(), b.linearVelocity.data(), 3) &&
         same(a.angularVelocity.data(), b.angularVelocity.data(), 3);
}

Scene windBlown() {
  Scene scene;
  scene.world.wind.velocity = Vec3(7.0, 1.0, 0.0);
  scene.world.wind.shear.profile = WindShear::Profile::PowerLaw;
  scene.world.wind.gusts.push_back(Gust{0.2, 0.5, Vec3(2.0, 0.0, 1.0)});
  scene.world.wind.turbulence = TurbulenceSettings{};
  for (int i = 0; i < 600; ++i) {
    const double x = i;
    const Vec3 p(1.5 * (i % 25), 1.5 * (i / 25), 30.0 + (i % 3));
    const Vec3 v(std::sin(x), std::cos(0.5 * x), 2.0 * std::sin(0.3 * x));
    BodySpec b = i % 8 == 5 ? testing::plateBody("plate" + std::to_string(i), Vec3(0.3, 0.2, 0.004),
                                                 0.05, p, v)
                            : testing::sphereBody("ball" + std::to_string(i), 0.05, 0.02, p, v);
    b.angularVelocity = Vec3(std::cos(x), 30.0 * std::sin(x), 1.0);
    scene.bodies.push_back(b);
  }
  return scene;
}

class ParallelTrajectory : public ::testing::TestWithParam<std::string> {};

TEST_P(ParallelTrajectory, IsBitwiseTheSameForAnyThreadCount) {
  const Scene scene = windBlown();
  const auto run = [&](unsigned threads) {
    auto engine = createBackend(GetParam());
    SimulationOptions options;
    options.threads = threads;
    Simulation sim(scene, *engine, options);
    std::vector<BodyState> trajectory;
    // 1.5 s; 0.5 s in the sanitizer build (tests/support/sanitized.h), still bitwise the same.
    const int steps = testing::unlessSanitized(90, 30);
    for (int k = 0; k < steps; ++k) {
      sim.step(1.0 / 60.0);
      if (k % 10 == 9) trajectory.insert(trajectory.end(), sim.states().begin(), sim.states().end());
    }
    return trajectory;
  };
  const std::vector<BodyState> expected = run(1);
  // The wind has moved the bodies far from the ballistic path: the forces are in the comparison.
  ASSERT_FALSE(expected.empty());
  for (unsigned n : {2u, 3u, 8u}) {
    const std::vector<BodyState> trajectory = run(n);
    ASSERT_EQ(trajectory.size(), expected.size());
    std::size_t mismatches = 0;
    for (std::size_t i = 0; i < trajectory.size(); ++i)
      mismatches += !sameBits(trajectory[i], expected[i]);
    EXPECT_EQ(mismatches, 0u) << n << " threads on " << GetParam();
  }
}

// Control: the comparison sees a difference in the forces (the same run without the gust).
TEST_P(ParallelTrajectory, TheComparisonSeesAChangedForce) {
  Scene a = windBlown(), b = windBlown();
  b.world.wind.gusts.clear();
  auto ea = createBackend(GetParam()), eb = createBackend(GetParam());
  Simulation sa(a, *ea), sb(b, *eb);
  for (int k = 0; k < 30; ++k) {
    sa.step(1.0 / 60.0);
    sb.step(1.0 / 60.0);
  }
  std::size_t differ = 0;
  for (std::size_t i = 0; i < sa.states().size(); ++i)
    differ += !sameBits(sa.states()[i], sb.states()[i]);
  EXPECT_EQ(differ, sa.states().size());
}

INSTANTIATE_TEST_SUITE_P(Backends, ParallelTrajectory, ::testing::ValuesIn(availableBackends()),
                         [](const auto& p) { return p.param; });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(ParallelTrajectory);

}  // namespace
}  // namespace gale
