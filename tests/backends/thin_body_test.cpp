// Thin bodies on the ground and small fast bodies against thin obstacles, on every compiled
// backend, at the game step of 1/60 s (docs/reliability.md, "Thin and fast bodies"). World frame,
// SI units (m, s, kg, rad).

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gale/backends/registry.h"
#include "gale/core/backend.h"
#include "scene_builders.h"

namespace gale {
namespace {

using testing::boxDesc;
using testing::sphereDesc;

constexpr double kDt = 1.0 / 60.0;  // s
constexpr double kG = 9.81;         // m/s^2

// A playing card: 63 x 88 mm, 0.1 mm thick, of paper at 750 kg/m^3 (0.42 g).
const Vec3 kCard(0.063, 0.088, 1e-4);  // m
constexpr double kPaperDensity = 750.0;  // kg/m^3
constexpr double kTableHeight = 0.75;    // m
// How far the card may be from lying on what carries it: its lowest corner within 1 mm of the
// surface, below or above.
constexpr double kRestTolerance = 1e-3;  // m

double cardMass() { return kPaperDensity * kCard.prod(); }

// The engines that sweep fast bodies between steps (the Bullet adapter's predictive contacts).
// Without it, an engine holds only below the speed limit of docs/reliability.md.
bool hasContinuousCollision(const std::string& backend) { return backend == "bullet"; }

class ThinBodies : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<Backend> make() {
    auto b = createBackend(GetParam());
    b->setGravity(Vec3(0, 0, -kG));
    return b;
  }
};

// The height (m) of the lowest corner of a box of full sizes `size` whose centre is its COM.
double lowestCorner(const BodyState& s, const Vec3& size) {
  const Mat3 r = s.orientation.toRotationMatrix();
  return s.com.z() - 0.5 * (r.row(2).cwiseAbs().dot(size));
}

// The orientations the card is dropped in: flat, tilted 30 degrees about its short side, 60
// degrees about a diagonal, and nearly on its long edge (80 degrees).
std::vector<Quat> dropOrientations() {
  return {Quat::Identity(), Quat(Eigen::AngleAxisd(std::numbers::pi / 6, Vec3::UnitX())),
          Quat(Eigen::AngleAxisd(std::numbers::pi / 3, Vec3(1, 1, 0).normalized())),
          Quat(Eigen::AngleAxisd(80.0 * std::numbers::pi / 180.0, Vec3::UnitY()))};
}

// Drops the card with its COM at `height` above `surface` (m) onto what is there, steps 1 s (it
// lands after 0.39 s from a table's height), then 5 s more, and checks every step of those 5 s:
// the card lies within kRestTolerance of the surface, flat, and still.
void expectCardRests(Backend& b, double surface, double height, const Quat& orientation,
                     const std::string& what) {
  const BodyId card =
      b.createBody(boxDesc(kCard, cardMass(), Vec3(0, 0, surface + height), orientation));
  for (int i = 0; i < 60; ++i) b.step(kDt);
  double lowest = 1e9, highest = -1e9, fastest = 0.0, spin = 0.0, leastUp = 1.0;
  for (int i = 0; i < 300; ++i) {
    b.step(kDt);
    const BodyState s = b.state(card);
    const double corner = lowestCorner(s, kCard) - surface;
    lowest = std::min(lowest, corner);
    highest = std::max(highest, corner);
    fastest = std::max(fastest, s.linearVelocity.norm());
    spin = std::max(spin, s.angularVelocity.norm());
    leastUp = std::min(leastUp, std::abs((s.orientation * Vec3::UnitZ()).z()));
  }
  EXPECT_GT(lowest, -kRestTolerance) << what << ": sank under the surface";
  EXPECT_LT(highest, kRestTolerance) << what << ": not lying on the surface";
  // Lying on a face: its normal within 1 degree of the vertical.
  EXPECT_GT(leastUp, std::cos(std::numbers::pi / 180.0)) << what;
  // Still: no jitter (a step's fall under gravity alone is g dt = 0.16 m/s).
  EXPECT_LT(fastest, 1e-3) << what;
  EXPECT_LT(spin, 1e-2) << what;
}

TEST_P(ThinBodies, ACardDroppedFromATableRestsOnTheGround) {
  // The card lands at 3.8 m/s, 6.4 cm a step: 640 times its thickness.
  int k = 0;
  for (const Quat& q : dropOrientations()) {
    auto b = make();
    b->setGround(GroundDesc{});
    expectCardRests(*b, 0.0, kTableHeight, q, "orientation " + std::to_string(k++));
  }
}

TEST_P(ThinBodies, ACardRestsOnAStaticFloor) {
  // The same drops onto a static box 10 cm thick instead of the ground plane.
  int k = 0;
  for (const Quat& q : dropOrientations()) {
    auto b = make();
    BodyDesc floor = boxDesc(Vec3(2, 2, 0.1), 1.0, Vec3(0, 0, -0.05));
    floor.isStatic = true;
    b->createBody(floor);
    expectCardRests(*b, 0.0, kTableHeight, q, "orientation " + std::to_string(k++));
  }
}

TEST_P(ThinBodies, ACardLandsOnAThinTableTop) {
  // A table top 2 cm thick, its top at 0.75 m; the card dropped from 0.75 m above it lands at
  // 3.8 m/s, tilted: its corner then moves 6.4 cm a step, three times the top's thickness, and
  // only continuous collision keeps it on the top (the ODE limit for the card's COM against a
  // 2 cm plate is (0.01 m + 0.05 mm) / dt = 0.6 m/s).
  if (!hasContinuousCollision(GetParam())) GTEST_SKIP() << "above this engine's speed limit";
  int k = 0;
  for (const Quat& q : dropOrientations()) {
    auto b = make();
    BodyDesc top = boxDesc(Vec3(1.2, 0.8, 0.02), 1.0, Vec3(0, 0, kTableHeight - 0.01));
    top.isStatic = true;
    b->createBody(top);
    expectCardRests(*b, kTableHeight, kTableHeight, q, "orientation " + std::to_string(k++));
  }
}

// A 1 cm ball (5 mm radius, 4 g: steel) fired along `direction` (in the x-y plane, x > 0) at a
// static wall 5 mm thick whose near face is the plane x = 0.5 m, without gravity, from `phases`
// starting points spread over one step's travel. Returns how many of the shots got their centre
// past the middle of the wall.
constexpr double kBallRadius = 0.005;  // m
constexpr double kWallThickness = 0.005;  // m
constexpr double kWallFace = 0.5;  // m

int shotsThroughTheWall(const std::string& backend, const Vec3& direction, double speed,
                        int phases = 20) {
  int through = 0;
  const Vec3 d = direction.normalized();
  for (int k = 0; k < phases; ++k) {
    auto b = createBackend(backend);
    b->setGravity(Vec3::Zero());
    // 40 m wide, so that a ball sliding along it (at up to 70 m/s) stays on it for the 6 steps.
    BodyDesc wall = boxDesc(Vec3(kWallThickness, 40, 1), 1.0,
                            Vec3(kWallFace + kWallThickness / 2, 0, 0));
    wall.isStatic = true;
    b->createBody(wall);
    // The centre starts 2 to 3 steps' travel (plus 1 mm) before touching the wall, on a line
    // that meets the wall's face at its middle.
    const double before = kBallRadius + 1e-3 + (2.0 + static_cast<double>(k) / phases) * speed * kDt;
    const Vec3 start = Vec3(kWallFace, 0, 0) - d * (before / d.x());
    BodyDesc ball = sphereDesc(kBallRadius, 0.004, start);
    ball.linearVelocity = speed * d;
    const BodyId id = b->createBody(ball);
    double farthest = -1e9;
    for (int i = 0; i < 6; ++i) {
      b->step(kDt);
      farthest = std::max(farthest, b->state(id).com.x());
    }
    if (farthest > kWallFace + kWallThickness / 2) ++through;
  }
  return through;
}

// The speed (m/s) below which an engine without continuous collision holds a ball of radius r
// against a plate of thickness T: (r + T / 2) / dt. A shot is caught while its centre is still
// in front of the plate's middle only if one step cannot carry it over the r + T / 2 from first
// touching the plate to that middle (past it, the contact pushes it out of the far face).
constexpr double kSpeedLimit = (kBallRadius + kWallThickness / 2) / kDt;  // 0.45 m/s

TEST_P(ThinBodies, ASmallBallBelowTheSpeedLimitDoesNotPassAThinWall) {
  for (const double fraction : {0.5, 0.9, 1.0}) {
    EXPECT_EQ(shotsThroughTheWall(GetParam(), Vec3::UnitX(), fraction * kSpeedLimit), 0)
        << fraction << " of the limit";
  }
  // Obliquely, at 45 degrees, the limit holds for the speed across the wall.
  EXPECT_EQ(shotsThroughTheWall(GetParam(), Vec3(1, 1, 0), 0.9 * std::sqrt(2.0) * kSpeedLimit), 0);
}

TEST_P(ThinBodies, TheSpeedLimitIsTheEnginesWithoutContinuousCollision) {
  // Without continuous collision the limit is a real one: a little above it some shots pass,
  // and at game speeds nearly all. (Documents the limit; an engine that sweeps is tested below.)
  if (hasContinuousCollision(GetParam())) GTEST_SKIP() << "sweeps fast bodies";
  EXPECT_GT(shotsThroughTheWall(GetParam(), Vec3::UnitX(), 1.2 * kSpeedLimit), 0);
  EXPECT_GE(shotsThroughTheWall(GetParam(), Vec3::UnitX(), 50.0), 19);
}

TEST_P(ThinBodies, ASmallFastBallDoesNotPassAThinWallWithContinuousCollision) {
  // 50 to 100 m/s (0.8 to 1.7 m a step), 110 to 220 times the speed limit above, head on and at
  // 45 degrees.
  if (!hasContinuousCollision(GetParam())) GTEST_SKIP() << "no continuous collision";
  for (const double speed : {50.0, 100.0}) {
    EXPECT_EQ(shotsThroughTheWall(GetParam(), Vec3::UnitX(), speed), 0) << speed << " m/s";
    EXPECT_EQ(shotsThroughTheWall(GetParam(), Vec3(1, 1, 0), speed), 0) << speed << " m/s, 45 deg";
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, ThinBodies, ::testing::ValuesIn(availableBackends()),
                         [](const auto& param) { return param.param; });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(ThinBodies);

}  // namespace
}  // namespace gale
