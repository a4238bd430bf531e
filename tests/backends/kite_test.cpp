// The shipped kite (scenes/kite.scene) flies for 30 s on every compiled backend at the default
// 60 Hz step: after it settles it stays high in the middle of the wind window, on a taut line,
// without spinning up, tumbling or diving into the ground. A kite that falls, drifts to the edge
// of the window or starts to loop fails one of the bands below.

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "gale/core/simulation.h"
#include "gale/loaders/scene_loader.h"
#include "gale/backends/registry.h"

namespace gale {
namespace {

constexpr double kDt = 1.0 / 60.0;        // s, the default step of `gale run`
constexpr double kDuration = 30.0;        // s of simulated flight
constexpr double kSettle = 5.0;           // s: the launch transient is over well before this
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

// Bands, checked from kSettle to kDuration. They hold the converged flight (dt = 0.25 ms, `gale
// run scenes/kite.scene --dt 0.00025`, the same on both engines): elevation 40.6..59.7 deg,
// |azimuth| up to 33.8 deg in the gust and turbulence, height above 7.17 m, |omega| up to
// 2.49 rad/s; at 1/60 s ODE gives 44.2..59.0, 26.9, 7.65 and 2.03, Bullet 46.2..58.8, 22.8, 7.90
// and 1.82 (docs/validation.md, "Game steps against converged runs"). Each with its reason:
constexpr double kMinElevation = 30.0;  // deg: lower means it is sinking toward the window's edge
constexpr double kMaxElevation = 65.0;  // deg: higher means it lost its trim and is looping over
constexpr double kMaxAzimuth = 40.0;    // deg: the converged kite swings to 34; more is a side dive
constexpr double kMinHeight = 5.5;      // m: 10 m of line at 30 deg above the 0.5 m anchor
constexpr double kMaxSpin = 3.5;        // rad/s: the converged kite rocks at up to 2.5; a loop or
                                        // tumble is more
constexpr double kMinLineFraction = 0.97;  // of the launch distance: the line stays taut

struct KiteBodies {
  std::size_t left = 0, right = 0;
  Vec3 anchor = Vec3::Zero();  // m, the tether's joint to the world
};

KiteBodies findKite(const Scene& s) {
  KiteBodies k;
  const std::optional<std::size_t> left = s.findBody("KiteLeft");
  const std::optional<std::size_t> right = s.findBody("KiteRight");
  if (!left || !right) throw std::runtime_error("kite.scene has no KiteLeft/KiteRight");
  k.left = *left;
  k.right = *right;
  const auto world = std::find_if(s.joints.begin(), s.joints.end(),
                                  [](const JointSpec& j) { return !j.body2.has_value(); });
  if (world == s.joints.end()) throw std::runtime_error("kite.scene has no joint to the world");
  k.anchor = world->anchor;
  return k;
}

// Centre of mass of the two welded sail halves (m, world).
Vec3 kiteCentre(const Scene& s, const KiteBodies& k, std::span<const BodyState> states) {
  const double ml = s.bodies[k.left].mass, mr = s.bodies[k.right].mass;
  return (ml * states[k.left].com + mr * states[k.right].com) / (ml + mr);
}

class KiteFlight : public ::testing::TestWithParam<std::string> {};

TEST_P(KiteFlight, FliesSteadilyForThirtySeconds) {
  const Scene scene = loadSceneFile(std::string(GALE_SOURCE_DIR) + "/scenes/kite.scene").scene;
  const KiteBodies k = findKite(scene);
  ASSERT_GT(scene.world.wind.velocity.x(), 0.0);  // the wind window opens toward +x
  auto backend = createBackend(GetParam());
  Simulation sim(scene, *backend);
  const double launchDistance = (kiteCentre(scene, k, sim.states()) - k.anchor).norm();

  double minElevation = 90.0, maxElevation = -90.0, maxAzimuth = 0.0, minHeight = 1e9,
         maxSpin = 0.0, minDistance = 1e9;
  const long steps = std::lround(kDuration / kDt);
  for (long i = 1; i <= steps; ++i) {
    sim.step(kDt);
    const auto states = sim.states();
    for (std::size_t b = 0; b < states.size(); ++b) {
      const BodyState& st = states[b];
      ASSERT_TRUE(st.com.allFinite() && st.orientation.coeffs().allFinite() &&
                  st.linearVelocity.allFinite() && st.angularVelocity.allFinite())
          << scene.bodies[b].name << " at t = " << sim.time() << " s";
    }
    if (sim.time() < kSettle) continue;
    const Vec3 c = kiteCentre(scene, k, states);
    const Vec3 r = c - k.anchor;
    const double elevation = std::atan2(r.z(), std::hypot(r.x(), r.y())) * kDegPerRad;
    minElevation = std::min(minElevation, elevation);
    maxElevation = std::max(maxElevation, elevation);
    maxAzimuth = std::max(maxAzimuth, std::abs(std::atan2(r.y(), r.x())) * kDegPerRad);
    minHeight = std::min(minHeight, c.z());
    maxSpin = std::max(maxSpin, states[k.right].angularVelocity.norm());
    minDistance = std::min(minDistance, r.norm());
  }
  std::cout << "[ kite     ] " << GetParam() << ": elevation " << minElevation << ".."
            << maxElevation << " deg, |azimuth| <= " << maxAzimuth << " deg, height >= "
            << minHeight << " m, |omega| <= " << maxSpin << " rad/s, line >= "
            << minDistance / launchDistance << " of its launch length\n";
  EXPECT_GE(minElevation, kMinElevation);
  EXPECT_LE(maxElevation, kMaxElevation);
  EXPECT_LE(maxAzimuth, kMaxAzimuth);
  EXPECT_GE(minHeight, kMinHeight);
  EXPECT_LE(maxSpin, kMaxSpin);
  EXPECT_GE(minDistance, kMinLineFraction * launchDistance);
}

INSTANTIATE_TEST_SUITE_P(Backends, KiteFlight, ::testing::ValuesIn(availableBackends()),
                         [](const auto& param) { return param.param; });

}  // namespace
}  // namespace gale
