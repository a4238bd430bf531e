// The Bullet adapter's fallback (backends/bullet/bullet_backend.cpp, BulletBackend::doStep): a
// step of a small jointed world is solved directly (btMLCPSolver with the Dantzig LCP); when
// that ends with a non-finite motion, the step is taken again from the saved motion with
// sequential impulses. SI units: m, m/s, rad/s, kg, s.

#include "gale/bullet/bullet_backend.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <BulletDynamics/MLCPSolvers/btDantzigSolver.h>
#include <BulletDynamics/MLCPSolvers/btMLCPSolver.h>
#include <btBulletDynamicsCommon.h>
#include <gtest/gtest.h>

#include "gale/core/backend.h"
#include "scene_builders.h"

namespace gale {
namespace {

constexpr double kDt = 1.0 / 60.0;
constexpr int kSteps = 300;

// Two 1 kg spheres (radius 0.1 m) 0.5 m apart, each pinned to the world by a ball joint at the
// point P half-way between them and pinned to each other there too: three ball joints, 9
// constraint rows for 6 removed freedoms, so the direct system is singular. The first sphere
// spins at (1, 5, 2) rad/s, under gravity.
void pinnedPair(BulletBackend& b) {
  const BodyId a = b.createBody(testing::sphereDesc(0.1, 1.0, Vec3(0, 0, 1)));
  const BodyId c = b.createBody(testing::sphereDesc(0.1, 1.0, Vec3(0.5, 0, 1)));
  const Vec3 p(0.25, 0, 1);
  b.createBallJoint(a, BodyId{}, p);
  b.createBallJoint(c, BodyId{}, p);
  b.createBallJoint(a, c, p);
  BodyState s = b.state(a);
  s.angularVelocity = Vec3(1, 5, 2);
  b.setBodyState(a, s);
}

bool finite(const BodyState& s) {
  return s.position.allFinite() && s.orientation.coeffs().allFinite() &&
         s.linearVelocity.allFinite() && s.angularVelocity.allFinite();
}

bool allFinite(const BulletBackend& b) {
  for (std::size_t i = 0; i < b.bodyCount(); ++i)
    if (!finite(b.state(b.bodyId(static_cast<std::uint32_t>(i))))) return false;
  return true;
}

TEST(BulletFallback, ControlTheDirectSolverAloneEndsNonFinite) {
  // The same world stepped with the adapter's direct solver and nothing else (through the
  // native world, one Bullet step of kDt a step): its motion stops being finite.
  BulletBackend b;
  pinnedPair(b);
  btDantzigSolver dantzig;
  btMLCPSolver direct(&dantzig);
  b.world().setConstraintSolver(&direct);
  int firstNonFinite = -1;
  for (int k = 0; k < kSteps && firstNonFinite < 0; ++k) {
    b.world().stepSimulation(kDt, 0);
    if (!allFinite(b)) firstNonFinite = k;
  }
  EXPECT_GE(firstNonFinite, 0);
  // The world does not own the solver; leave it none to point at once `direct` is gone.
  b.world().setConstraintSolver(nullptr);
}

TEST(BulletFallback, ANonFiniteDirectStepIsRedoneWithSequentialImpulses) {
  // The world holds 3 joints (at most kDirectSolverJoints), no contacts and no two joints
  // between the same two bodies, so every step is first solved directly; the solver the world
  // holds after a step is the direct one, or the sequential-impulse one when the direct step
  // ended non-finite and was redone. Both happen; every state stays finite and the pins hold.
  BulletBackend b;
  pinnedPair(b);
  int direct = 0, redone = 0;
  double worstGap = 0.0;
  std::vector<JointError> errors(b.jointCount());
  for (int k = 0; k < kSteps; ++k) {
    b.step(kDt);
    const int type = b.world().getConstraintSolver()->getSolverType();
    if (type == BT_MLCP_SOLVER) ++direct;
    if (type == BT_SEQUENTIAL_IMPULSE_SOLVER) ++redone;
    ASSERT_TRUE(allFinite(b)) << "step " << k;
    b.readJointErrors(errors);
    for (const JointError& e : errors) worstGap = std::max(worstGap, e.gap);
  }
  EXPECT_EQ(direct + redone, kSteps);
  EXPECT_GE(redone, 1);
  EXPECT_GE(direct, 1);
  EXPECT_LT(worstGap, 0.01);  // m: the three pins stay together
}

}  // namespace
}  // namespace gale
