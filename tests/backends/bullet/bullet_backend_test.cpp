// Adapter-specific tests of the Bullet backend, with analytic references where there are any.

#include "gale/bullet/bullet_backend.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <vector>

#include <btBulletDynamicsCommon.h>
#include <gtest/gtest.h>

#include "gale/core/backend.h"
#include "gale/core/shape.h"

namespace gale {
namespace {

constexpr double kG = 9.81;  // m/s^2, the default gravity magnitude

Shape sphereShape(double radius) {
  Shape s;
  s.type = ShapeType::Sphere;
  s.radius = radius;
  return s;
}

Shape boxShape(const Vec3& size) {
  Shape s;
  s.type = ShapeType::Box;
  s.size = size;
  return s;
}

BodyDesc solid(const Shape& shape, double mass, const Vec3& position) {
  BodyDesc d;
  d.shape = shape;
  d.mass = mass;
  d.inertia = shapeCentroidalInertia(shape, mass);
  d.position = position;
  return d;
}

// A symmetric positive definite tensor (kg m^2) whose principal axes are not the reference axes.
Mat3 fullInertia() {
  const Mat3 q = Eigen::AngleAxisd(0.5, Vec3(0.3, -1.0, 0.4).normalized()).toRotationMatrix();
  return q * Vec3(0.03, 0.05, 0.09).asDiagonal() * q.transpose();
}

Quat someOrientation() { return Quat(Eigen::AngleAxisd(0.7, Vec3(1.0, 2.0, 3.0).normalized())); }

void expectVecNear(const Vec3& actual, const Vec3& expected, double tol, const char* what) {
  EXPECT_LE((actual - expected).norm(), tol)
      << what << ": actual (" << actual.transpose() << ") expected (" << expected.transpose()
      << ")";
}

void expectRotationNear(const Quat& actual, const Quat& expected, double tol) {
  EXPECT_LE((actual.toRotationMatrix() - expected.toRotationMatrix()).norm(), tol);
}

// A body's anchor point that sat at `worldAnchor` at creation, in the world now.
struct BodyPoint {
  Vec3 local;  // in the body reference frame (m)
  BodyPoint(const BodyDesc& d, const Vec3& worldAnchor)
      : local(d.orientation.conjugate() * (worldAnchor - d.position)) {}
  Vec3 at(const BodyState& s) const { return s.position + s.orientation * local; }
};

TEST(BulletBackend, NameAndCapabilities) {
  BulletBackend backend;
  EXPECT_EQ(backend.name(), "bullet");
  const BackendCapabilities caps = backend.capabilities();
  EXPECT_TRUE(caps.ground);
  EXPECT_TRUE(caps.ballJoints);
  EXPECT_TRUE(caps.bodyContacts);
}

TEST(BulletBackend, IdsAreConsecutive) {
  BulletBackend backend;
  BodyDesc fixed = solid(boxShape(Vec3(1.0, 1.0, 1.0)), 1.0, Vec3(5.0, 0.0, 0.0));
  fixed.isStatic = true;
  EXPECT_EQ(backend.createBody(solid(sphereShape(0.1), 1.0, Vec3::Zero())).index, 0u);
  EXPECT_EQ(backend.createBody(fixed).index, 1u);
  EXPECT_EQ(backend.createBody(solid(sphereShape(0.1), 1.0, Vec3(0.0, 3.0, 0.0))).index, 2u);
  EXPECT_EQ(backend.bodyCount(), 3u);
}

// Before any step the reported state is the creation state, whatever the COM offset, the
// principal axes and the shape placement.
TEST(BulletBackend, StatesReadBackEqualCreationBeforeAnyStep) {
  BulletBackend backend;
  BodyDesc d = solid(boxShape(Vec3(0.4, 0.2, 0.1)), 2.0, Vec3(1.0, 2.0, 3.0));
  d.shape.center = Vec3(0.1, 0.2, 0.05);
  d.shape.orientation = Quat(Eigen::AngleAxisd(0.3, Vec3::UnitZ()));
  d.inertia = fullInertia();
  d.comOffset = Vec3(0.05, -0.1, 0.2);
  d.orientation = someOrientation();
  d.linearVelocity = Vec3(0.5, -1.0, 2.0);
  d.angularVelocity = Vec3(3.0, -2.0, 1.0);
  const BodyId id = backend.createBody(d);

  BodyDesc fixed = solid(sphereShape(0.3), 1.0, Vec3(-2.0, 0.0, 1.0));
  fixed.isStatic = true;
  fixed.orientation = Quat(Eigen::AngleAxisd(-1.1, Vec3(0.0, 1.0, 1.0).normalized()));
  fixed.comOffset = Vec3(0.0, 0.0, 0.1);
  const BodyId fixedId = backend.createBody(fixed);

  const BodyState s = backend.state(id);
  expectVecNear(s.position, d.position, 1e-12, "position");
  expectRotationNear(s.orientation, d.orientation, 1e-12);
  expectVecNear(s.com, d.position + d.orientation * d.comOffset, 1e-12, "com");
  expectVecNear(s.linearVelocity, d.linearVelocity, 1e-12, "linear velocity");
  expectVecNear(s.angularVelocity, d.angularVelocity, 1e-12, "angular velocity");

  const BodyState f = backend.state(fixedId);
  expectVecNear(f.position, fixed.position, 1e-12, "static position");
  expectRotationNear(f.orientation, fixed.orientation, 1e-12);
  expectVecNear(f.com, fixed.position + fixed.orientation * fixed.comOffset, 1e-12, "static com");
  EXPECT_EQ(f.linearVelocity, Vec3::Zero());
  EXPECT_EQ(f.angularVelocity, Vec3::Zero());

  std::vector<BodyState> all(backend.bodyCount());
  backend.readStates(all);
  EXPECT_EQ(all[0].position, s.position);
  EXPECT_EQ(all[0].orientation.coeffs(), s.orientation.coeffs());
  EXPECT_EQ(all[0].linearVelocity, s.linearVelocity);
  EXPECT_EQ(all[1].position, f.position);
}

// Bullet integrates semi-implicit Euler: v_n = n g dt, drop_n = g dt^2 n (n + 1) / 2.
TEST(BulletBackend, FreeFallIsSemiImplicitEuler) {
  BulletBackend backend;
  BodyDesc d = solid(sphereShape(0.1), 1.5, Vec3(0.3, -0.2, 10.0));
  d.comOffset = Vec3(0.0, 0.0, 0.05);
  const BodyId id = backend.createBody(d);
  const double dt = 0.01;
  const int n = 100;
  for (int i = 0; i < n; ++i) backend.step(dt);
  const BodyState s = backend.state(id);
  EXPECT_NEAR(s.linearVelocity.z(), -n * kG * dt, 1e-12);
  EXPECT_NEAR(s.position.z(), 10.0 - kG * dt * dt * n * (n + 1) / 2.0, 1e-12);
  EXPECT_NEAR(s.position.x(), 0.3, 1e-12);
  EXPECT_NEAR(s.position.y(), -0.2, 1e-12);
  EXPECT_NEAR(s.linearVelocity.x(), 0.0, 1e-12);
}

// One call = one step of exactly dt, also for steps longer than Bullet's default 1/60 s.
TEST(BulletBackend, ExactlyOneStepPerCall) {
  for (const double dt : {1.0 / 240.0, 1.0 / 60.0, 0.1, 0.5}) {
    BulletBackend backend;
    const BodyId id = backend.createBody(solid(sphereShape(0.1), 1.0, Vec3(0.0, 0.0, 100.0)));
    backend.step(dt);
    const BodyState s = backend.state(id);
    EXPECT_NEAR(s.linearVelocity.z(), -kG * dt, 1e-12) << "dt = " << dt;
    EXPECT_NEAR(s.position.z(), 100.0 - kG * dt * dt, 1e-12) << "dt = " << dt;
  }
}

TEST(BulletBackend, GravityChangeAppliesToExistingBodies) {
  BulletBackend backend;
  const BodyId id = backend.createBody(solid(sphereShape(0.1), 1.0, Vec3::Zero()));
  backend.setGravity(Vec3(1.0, 2.0, -3.0));
  backend.step(0.1);
  expectVecNear(backend.state(id).linearVelocity, Vec3(0.1, 0.2, -0.3), 1e-12, "velocity");
}

// A force acts during the next step only.
TEST(BulletBackend, ForcesAreClearedAfterAStep) {
  BulletBackend backend;
  backend.setGravity(Vec3::Zero());
  const BodyId id = backend.createBody(solid(sphereShape(0.1), 2.0, Vec3::Zero()));
  const double dt = 0.1;
  backend.addForceAtPoint(id, Vec3(3.0, 0.0, 0.0), backend.state(id).com);
  backend.step(dt);
  EXPECT_NEAR(backend.state(id).linearVelocity.x(), 3.0 / 2.0 * dt, 1e-12);
  backend.step(dt);
  const BodyState s = backend.state(id);
  EXPECT_NEAR(s.linearVelocity.x(), 3.0 / 2.0 * dt, 1e-12);
  EXPECT_NEAR(s.position.x(), 2.0 * 3.0 / 2.0 * dt * dt, 1e-12);
}

// A pure torque couple on a body with a full inertia tensor: one step changes omega by exactly
// dt I_world^-1 tau, I_world = R I R^T (R = reference orientation), and nothing else.
TEST(BulletBackend, FullInertiaTensorIsHonoured) {
  BulletBackend backend;
  backend.setGravity(Vec3::Zero());
  BodyDesc d = solid(boxShape(Vec3(0.4, 0.2, 0.1)), 2.0, Vec3(1.0, 0.0, 0.0));
  d.inertia = fullInertia();
  d.orientation = someOrientation();
  d.comOffset = Vec3(0.02, 0.03, -0.04);
  const BodyId id = backend.createBody(d);

  const BodyState s0 = backend.state(id);
  expectRotationNear(s0.orientation, d.orientation, 1e-12);

  const Vec3 r(0.1, -0.05, 0.2);
  const Vec3 f(0.0, 1.5, -0.5);
  const AppliedForce couple[] = {{id, f, s0.com + r}, {id, -f, s0.com - r}};
  backend.addForces(couple);
  const double dt = 0.01;
  backend.step(dt);

  const Mat3 rot = d.orientation.toRotationMatrix();
  const Mat3 worldInertia = rot * d.inertia * rot.transpose();
  const Vec3 torque = 2.0 * r.cross(f);
  const Vec3 expected = dt * worldInertia.inverse() * torque;
  const BodyState s1 = backend.state(id);
  expectVecNear(s1.angularVelocity, expected, 1e-12 * expected.norm(), "delta omega");
  expectVecNear(s1.linearVelocity, Vec3::Zero(), 1e-14, "linear velocity");
  expectVecNear(s1.com, s0.com, 1e-14, "com");
  // The reference orientation turned by omega dt about the world axis.
  const Quat turned = Quat(Eigen::AngleAxisd(expected.norm() * dt, expected.normalized())) *
                      d.orientation;
  expectRotationNear(s1.orientation, turned, 1e-12);
}

// A force at a point off the COM gives F/m and I_world^-1 (r x F).
TEST(BulletBackend, ForceOffTheComProducesTorque) {
  BulletBackend backend;
  backend.setGravity(Vec3::Zero());
  BodyDesc d = solid(boxShape(Vec3(0.4, 0.2, 0.1)), 2.0, Vec3(0.0, 1.0, 2.0));
  d.inertia = fullInertia();
  d.orientation = someOrientation();
  d.comOffset = Vec3(0.1, 0.0, 0.0);
  const BodyId id = backend.createBody(d);
  const Vec3 r(0.3, 0.0, 0.1);
  const Vec3 f(0.0, 0.0, 2.0);
  backend.addForceAtPoint(id, f, backend.state(id).com + r);
  const double dt = 0.01;
  backend.step(dt);
  const Mat3 rot = d.orientation.toRotationMatrix();
  const Mat3 worldInertia = rot * d.inertia * rot.transpose();
  const Vec3 expectedOmega = dt * worldInertia.inverse() * r.cross(f);
  const BodyState s = backend.state(id);
  expectVecNear(s.linearVelocity, dt * f / d.mass, 1e-14, "linear velocity");
  expectVecNear(s.angularVelocity, expectedOmega, 1e-12 * expectedOmega.norm(), "omega");
}

// The COM, not the reference origin, is what a free body spins about.
TEST(BulletBackend, ComOffsetIsHonoured) {
  BulletBackend backend;
  backend.setGravity(Vec3::Zero());
  BodyDesc d = solid(sphereShape(0.2), 1.0, Vec3::Zero());
  d.comOffset = Vec3(0.0, 0.0, 0.5);
  d.angularVelocity = Vec3(2.0, 0.0, 0.0);
  const BodyId id = backend.createBody(d);
  const Vec3 com(0.0, 0.0, 0.5);
  const double dt = 0.01;
  for (int i = 1; i <= 100; ++i) {
    backend.step(dt);
    const BodyState s = backend.state(id);
    expectVecNear(s.com, com, 1e-14, "com");
    EXPECT_NEAR((s.position - com).norm(), 0.5, 1e-12);
    // The reference origin circles the COM: com - Rx(2 t) (0, 0, 0.5).
    const Quat expectedOrientation(Eigen::AngleAxisd(2.0 * i * dt, Vec3::UnitX()));
    expectVecNear(s.position, com - expectedOrientation * d.comOffset, 1e-11, "origin");
    expectRotationNear(s.orientation, expectedOrientation, 1e-11);
  }
  expectVecNear(backend.state(id).angularVelocity, d.angularVelocity, 1e-12, "omega");
}

// Bullet's own transform integration clamps a step's rotation to pi/4; the adapter's does not.
TEST(BulletBackend, FastSpinRotatesByOmegaDt) {
  BulletBackend backend;
  backend.setGravity(Vec3::Zero());
  BodyDesc d = solid(sphereShape(0.037), 0.145, Vec3::Zero());
  d.orientation = someOrientation();
  d.angularVelocity = Vec3(0.0, 0.0, 200.0);  // rad/s, a pitched baseball
  const BodyId id = backend.createBody(d);
  const double dt = 1.0 / 60.0;
  backend.step(dt);
  const Quat expected = Quat(Eigen::AngleAxisd(200.0 * dt, Vec3::UnitZ())) * d.orientation;
  expectRotationNear(backend.state(id).orientation, expected, 1e-12);
}

// The gyroscopic term is on: a free asymmetric body tumbling about a non-principal axis keeps
// its angular momentum I_world omega (without the term omega would stay constant while
// I_world rotates, and L would swing around by tens of percent).
TEST(BulletBackend, GyroscopicTermKeepsAngularMomentum) {
  BulletBackend backend;
  backend.setGravity(Vec3::Zero());
  BodyDesc d = solid(boxShape(Vec3(0.4, 0.2, 0.05)), 1.0, Vec3::Zero());
  d.inertia = fullInertia();
  d.angularVelocity = Vec3(3.0, 1.0, 2.0);
  const BodyId id = backend.createBody(d);
  auto momentum = [&](const BodyState& s) {
    const Mat3 rot = s.orientation.toRotationMatrix();
    return Vec3(rot * d.inertia * rot.transpose() * s.angularVelocity);
  };
  const Vec3 l0 = momentum(backend.state(id));
  double worst = 0.0;
  for (int i = 0; i < 240; ++i) {
    backend.step(1.0 / 240.0);
    worst = std::max(worst, (momentum(backend.state(id)) - l0).norm() / l0.norm());
  }
  EXPECT_LT(worst, 0.02);
}

// A thin plate spinning about its normal with a wobble, like a frisbee, at a game time step: the
// implicit gyroscopic term keeps its energy and angular momentum (the explicit one multiplies the
// energy by about 1e6 in these 5 s; none at all lets L drift by 11 %).
TEST(BulletBackend, SpinningPlateStaysStable) {
  BulletBackend backend;
  backend.setGravity(Vec3::Zero());
  BodyDesc d = solid(boxShape(Vec3(0.3, 0.3, 0.005)), 0.1, Vec3::Zero());
  d.angularVelocity = Vec3(2.0, 1.0, 20.0);
  const BodyId id = backend.createBody(d);
  auto momentum = [&](const BodyState& s) {
    const Mat3 rot = s.orientation.toRotationMatrix();
    return Vec3(rot * d.inertia * rot.transpose() * s.angularVelocity);
  };
  const Vec3 l0 = momentum(backend.state(id));
  const double e0 = 0.5 * d.angularVelocity.dot(l0);
  for (int i = 0; i < 300; ++i) {  // 5 s
    backend.step(1.0 / 60.0);
    const BodyState s = backend.state(id);
    const Vec3 l = momentum(s);
    const double e = 0.5 * s.angularVelocity.dot(l);
    ASSERT_LT(e, 1.001 * e0) << "step " << i;
    ASSERT_GT(e, 0.98 * e0) << "step " << i;
    ASSERT_LT((l - l0).norm(), 0.02 * l0.norm()) << "step " << i;
  }
}

// A rod pendulum released horizontally keeps its anchor. The rod has a COM offset, a full inertia
// tensor and a tilted reference frame, so its Bullet frame (principal axes at the COM) is far from
// the reference frame: the pivot must be expressed in the former.
TEST(BulletBackend, BallJointKeepsItsAnchor) {
  BulletBackend backend;
  BodyDesc rod = solid(boxShape(Vec3(1.0, 0.05, 0.05)), 1.0, Vec3(0.5, 0.0, 0.0));
  rod.inertia = fullInertia();
  rod.comOffset = Vec3(0.1, 0.02, 0.0);
  rod.orientation = Quat(Eigen::AngleAxisd(0.2, Vec3::UnitX()));
  const BodyId id = backend.createBody(rod);
  const Vec3 anchor = Vec3::Zero();
  backend.createBallJoint(id, BodyId{}, anchor);
  EXPECT_EQ(backend.jointCount(), 1u);
  const BodyPoint onRod(rod, anchor);
  double worst = 0.0;
  double lowest = 0.0;
  for (int i = 0; i < 480; ++i) {  // 2 s
    backend.step(1.0 / 240.0);
    const BodyState s = backend.state(id);
    worst = std::max(worst, (onRod.at(s) - anchor).norm());
    lowest = std::min(lowest, s.com.z());
  }
  EXPECT_LT(worst, 1e-3);
  EXPECT_LT(lowest, -0.5);  // it really swung
}

// Two rods in a chain, released horizontally: both joints hold.
TEST(BulletBackend, DoublePendulumKeepsItsAnchors) {
  BulletBackend backend;
  const BodyDesc a = solid(boxShape(Vec3(0.5, 0.05, 0.05)), 0.5, Vec3(0.25, 0.0, 0.0));
  BodyDesc b = solid(boxShape(Vec3(0.5, 0.05, 0.05)), 0.5, Vec3(0.75, 0.0, 0.0));
  b.comOffset = Vec3(0.1, 0.0, 0.0);  // a heavier tip
  const BodyId ia = backend.createBody(a);
  const BodyId ib = backend.createBody(b);
  const Vec3 top = Vec3::Zero();
  const Vec3 elbow(0.5, 0.0, 0.0);
  backend.createBallJoint(ia, BodyId{}, top);
  backend.createBallJoint(ia, ib, elbow);
  const BodyPoint aTop(a, top), aElbow(a, elbow), bElbow(b, elbow);
  double worst = 0.0;
  for (int i = 0; i < 480; ++i) {  // 2 s
    backend.step(1.0 / 240.0);
    const BodyState sa = backend.state(ia);
    const BodyState sb = backend.state(ib);
    worst = std::max(worst, (aTop.at(sa) - top).norm());
    worst = std::max(worst, (aElbow.at(sa) - bElbow.at(sb)).norm());
  }
  EXPECT_LT(worst, 2e-3);
}

// Small oscillations of a physical pendulum: T = 2 pi sqrt(I_pivot / (m g d)), d the pivot-COM
// distance. Checks that mass, inertia and COM are honoured through the joint.
TEST(BulletBackend, PhysicalPendulumPeriod) {
  BulletBackend backend;
  const double length = 0.8;
  const double mass = 2.0;
  const double amplitude = 0.05;  // rad
  const Vec3 pivot = Vec3::Zero();
  BodyDesc rod = solid(boxShape(Vec3(0.04, 0.04, length)), mass, Vec3::Zero());
  rod.comOffset = Vec3(0.0, 0.0, -0.5 * length - 0.1);  // a weight below the middle
  rod.orientation = Quat(Eigen::AngleAxisd(amplitude, Vec3::UnitX()));
  rod.position = pivot;  // reference origin at the pivot, the rod hanging along -z
  rod.shape.center = Vec3(0.0, 0.0, -0.5 * length);
  const BodyId id = backend.createBody(rod);
  backend.createBallJoint(id, BodyId{}, pivot);
  const double d = -rod.comOffset.z();
  const double inertiaAboutPivot = rod.inertia(0, 0) + mass * d * d;
  const double period = 2.0 * std::numbers::pi * std::sqrt(inertiaAboutPivot / (mass * kG * d));
  // Time the upward zero crossings of omega_x, interpolated within a step.
  const double dt = 1.0 / 480.0;
  std::vector<double> crossings;
  double previous = backend.state(id).angularVelocity.x();
  for (int i = 1; i <= 2400 && crossings.size() < 2; ++i) {
    backend.step(dt);
    const double w = backend.state(id).angularVelocity.x();
    if (previous < 0.0 && w >= 0.0) crossings.push_back((i - w / (w - previous)) * dt);
    previous = w;
  }
  ASSERT_EQ(crossings.size(), 2u);
  EXPECT_NEAR(crossings[1] - crossings[0], period, 2e-3 * period);
}

// A joint to a static body, given as the first body, holds like a joint to the world. The bob is
// nearly a point mass on a long lever, the case that needs the joints' extra solver iterations.
TEST(BulletBackend, BallJointToAStaticBody) {
  BulletBackend backend;
  BodyDesc post = solid(boxShape(Vec3(0.1, 0.1, 0.1)), 1.0, Vec3(0.0, 0.0, 0.0));
  post.isStatic = true;
  const BodyDesc bob = solid(sphereShape(0.05), 0.2, Vec3(0.0, 0.6, 0.0));
  const BodyId ip = backend.createBody(post);
  const BodyId ib = backend.createBody(bob);
  const Vec3 anchor(0.0, 0.1, 0.0);
  backend.createBallJoint(ip, ib, anchor);
  const BodyPoint onBob(bob, anchor);
  double worst = 0.0;
  double lowest = 0.0;
  for (int i = 0; i < 480; ++i) {
    backend.step(1.0 / 240.0);
    const BodyState s = backend.state(ib);
    worst = std::max(worst, (onBob.at(s) - anchor).norm());
    lowest = std::min(lowest, s.com.z());
  }
  EXPECT_LT(worst, 1e-3);
  EXPECT_LT(lowest, -0.45);
}

// A chain of rods dropped on the ground with a twist settles without exploding: joints and
// contacts together stay stable at a game time step.
TEST(BulletBackend, JointedChainSettlesOnTheGround) {
  BulletBackend backend;
  backend.setGround(GroundDesc{.height = 0.0, .friction = 0.8, .restitution = 0.0});
  const double link = 0.3;
  std::vector<BodyId> ids;
  for (int k = 0; k < 6; ++k) {
    BodyDesc d = solid(boxShape(Vec3(link, 0.04, 0.04)), 0.3, Vec3(link * (k + 0.5), 0.0, 0.5));
    d.angularVelocity = Vec3(0.0, 0.0, k % 2 ? 3.0 : -3.0);
    ids.push_back(backend.createBody(d));
    if (k > 0) backend.createBallJoint(ids[k], ids[k - 1], Vec3(link * k, 0.0, 0.5));
  }
  for (int i = 0; i < 180; ++i) backend.step(1.0 / 60.0);  // 3 s
  for (const BodyId id : ids) {
    const BodyState s = backend.state(id);
    EXPECT_LT(s.linearVelocity.norm(), 1e-2);
    EXPECT_LT(s.angularVelocity.norm(), 1e-1);
    EXPECT_NEAR(s.com.z(), 0.02, 2e-3);
  }
}

// Jointed bodies do not collide: two overlapping boxes stay where they are.
TEST(BulletBackend, JointedBodiesDoNotCollide) {
  BulletBackend backend;
  backend.setGravity(Vec3::Zero());
  const BodyDesc a = solid(boxShape(Vec3(0.4, 0.4, 0.4)), 1.0, Vec3(0.0, 0.0, 0.0));
  const BodyDesc b = solid(boxShape(Vec3(0.4, 0.4, 0.4)), 1.0, Vec3(0.2, 0.0, 0.0));
  const BodyId ia = backend.createBody(a);
  const BodyId ib = backend.createBody(b);
  backend.createBallJoint(ia, ib, Vec3(0.1, 0.0, 0.0));
  for (int i = 0; i < 60; ++i) backend.step(1.0 / 60.0);
  expectVecNear(backend.state(ia).position, a.position, 1e-9, "a");
  expectVecNear(backend.state(ib).position, b.position, 1e-9, "b");
}

// Without the joint the same overlap is pushed apart (so the test above means something).
TEST(BulletBackend, OverlappingBodiesWithoutJointAreSeparated) {
  BulletBackend backend;
  backend.setGravity(Vec3::Zero());
  const BodyId ia = backend.createBody(solid(boxShape(Vec3(0.4, 0.4, 0.4)), 1.0, Vec3::Zero()));
  const BodyId ib =
      backend.createBody(solid(boxShape(Vec3(0.4, 0.4, 0.4)), 1.0, Vec3(0.2, 0.0, 0.0)));
  for (int i = 0; i < 60; ++i) backend.step(1.0 / 60.0);
  EXPECT_GT(backend.state(ib).position.x() - backend.state(ia).position.x(), 0.3);
}

// A dropped sphere comes to rest on the ground plane with its centre at height + radius. A sphere's
// collision margin is its whole radius, so its contact surface is exact, and the contact's
// position correction leaves no measurable penetration at rest. (Boxes and cylinders keep their
// outer size too, but their edges are rounded by a margin of at most 10 % of the smallest half
// extent, capped at 4 cm.)
TEST(BulletBackend, SphereComesToRestOnTheGround) {
  BulletBackend backend;
  backend.setGround(GroundDesc{.height = 0.3, .friction = 0.5, .restitution = 0.0});
  const double radius = 0.1;
  const BodyId id = backend.createBody(solid(sphereShape(radius), 1.0, Vec3(0.0, 0.0, 1.0)));
  for (int i = 0; i < 240; ++i) backend.step(1.0 / 120.0);
  const BodyState s = backend.state(id);
  EXPECT_NEAR(s.com.z(), 0.3 + radius, 1e-6);
  EXPECT_LT(s.linearVelocity.norm(), 1e-6);
}

// The shape is placed by its centre and orientation in the reference frame, independently of the
// COM and the principal axes: a box whose pivot is at the centre of its base (3ds max style), with
// an off-centre COM and a full inertia tensor, dropped flat lands flat with its base on the
// ground, i.e. the reference origin at ground height.
TEST(BulletBackend, ShapeIsPlacedInTheReferenceFrame) {
  BulletBackend backend;
  backend.setGround(GroundDesc{.height = 0.0, .friction = 0.5, .restitution = 0.0});
  BodyDesc d = solid(boxShape(Vec3(0.4, 0.3, 0.1)), 1.0, Vec3(1.0, 2.0, 0.05));
  d.shape.center = Vec3(0.0, 0.0, 0.05);
  d.shape.orientation = Quat(Eigen::AngleAxisd(0.4, Vec3::UnitZ()));
  d.comOffset = Vec3(0.05, 0.02, 0.04);
  d.inertia = fullInertia();
  d.orientation = Quat(Eigen::AngleAxisd(-0.4, Vec3::UnitZ()));
  const BodyId id = backend.createBody(d);
  for (int i = 0; i < 120; ++i) backend.step(1.0 / 120.0);
  const BodyState s = backend.state(id);
  EXPECT_NEAR(s.position.z(), 0.0, 1e-6);
  expectVecNear(s.orientation * Vec3::UnitZ(), Vec3::UnitZ(), 1e-6, "base normal");  // flat
  EXPECT_LT(s.linearVelocity.norm(), 1e-4);
}

// A cylinder runs along its shape-local z: standing it rests on its base, lying it rests on its side.
TEST(BulletBackend, CylinderRunsAlongShapeZ) {
  BulletBackend backend;
  backend.setGround(GroundDesc{.height = 0.0, .friction = 0.5, .restitution = 0.0});
  Shape shape;
  shape.type = ShapeType::Cylinder;
  shape.radius = 0.1;
  shape.length = 0.6;
  const BodyId standing = backend.createBody(solid(shape, 1.0, Vec3(0.0, 0.0, 0.31)));
  shape.orientation = Quat(Eigen::AngleAxisd(0.5 * std::numbers::pi, Vec3::UnitX()));
  const BodyId lying = backend.createBody(solid(shape, 1.0, Vec3(2.0, 0.0, 0.11)));
  for (int i = 0; i < 120; ++i) backend.step(1.0 / 120.0);
  EXPECT_NEAR(backend.state(standing).com.z(), 0.3, 1e-5);
  EXPECT_NEAR(backend.state(lying).com.z(), 0.1, 1e-6);
}

// Ground friction is what the ground says (Bullet multiplies the two objects' coefficients): a box
// sliding on it decelerates at mu g.
TEST(BulletBackend, GroundFrictionIsTheGroundsValue) {
  for (const double mu : {0.2, 0.6}) {
    BulletBackend backend;
    backend.setGround(GroundDesc{.height = 0.0, .friction = mu, .restitution = 0.0});
    BodyDesc d = solid(boxShape(Vec3(0.2, 0.2, 0.2)), 1.0, Vec3(0.0, 0.0, 0.1));
    d.linearVelocity = Vec3(3.0, 0.0, 0.0);
    const BodyId id = backend.createBody(d);
    const double t = 0.5;
    for (int i = 0; i < 120; ++i) backend.step(t / 120.0);
    EXPECT_NEAR(backend.state(id).linearVelocity.x(), 3.0 - mu * kG * t, 0.01) << "mu = " << mu;
  }
}

// Ground restitution is what the ground says: the rebound speed is about e times the impact speed
// (a discrete contact: the bounce also undoes the step's gravity and the small penetration found
// one step late, which adds about 5 % here). With Bullet's default body restitution of 0 the
// product would be 0 and the sphere would not bounce at all.
TEST(BulletBackend, GroundRestitutionIsTheGroundsValue) {
  BulletBackend backend;
  backend.setGround(GroundDesc{.height = 0.0, .friction = 0.5, .restitution = 0.5});
  const BodyId id = backend.createBody(solid(sphereShape(0.1), 1.0, Vec3(0.0, 0.0, 1.1)));
  double impact = 0.0;
  double rebound = 0.0;
  for (int i = 0; i < 300; ++i) {
    backend.step(1.0 / 240.0);
    const double vz = backend.state(id).linearVelocity.z();
    if (rebound == 0.0) impact = std::min(impact, vz);
    if (vz > 0.0) rebound = std::max(rebound, vz);
  }
  EXPECT_NEAR(rebound / -impact, 0.5, 0.05);
}

// A static body ignores forces and gravity, and other bodies rest on it.
TEST(BulletBackend, StaticBodyDoesNotMove) {
  BulletBackend backend;
  BodyDesc table = solid(boxShape(Vec3(1.0, 1.0, 0.2)), 1.0, Vec3(0.0, 0.0, 0.8));
  table.isStatic = true;
  table.orientation = Quat(Eigen::AngleAxisd(0.3, Vec3::UnitZ()));
  table.shape.center = Vec3(0.0, 0.0, 0.2);  // the top face at 0.8 + 0.2 + 0.1 = 1.1 m
  const BodyId it = backend.createBody(table);
  const double radius = 0.1;
  const BodyId ib = backend.createBody(solid(sphereShape(radius), 1.0, Vec3(0.0, 0.0, 1.5)));
  for (int i = 0; i < 240; ++i) {
    backend.addForceAtPoint(it, Vec3(100.0, 0.0, 0.0), Vec3(0.5, 0.0, 1.0));
    backend.step(1.0 / 120.0);
  }
  const BodyState s = backend.state(it);
  EXPECT_EQ(s.position, table.position);
  expectRotationNear(s.orientation, table.orientation, 1e-15);
  EXPECT_EQ(s.linearVelocity, Vec3::Zero());
  EXPECT_NEAR(backend.state(ib).com.z(), 1.1 + radius, 1e-6);
}

// Bullet would put a body at rest to sleep after 2 s, and a sleeping body ignores forces.
TEST(BulletBackend, BodiesNeverSleep) {
  BulletBackend backend;
  backend.setGround(GroundDesc{.height = 0.0, .friction = 0.0, .restitution = 0.0});
  const BodyId id =
      backend.createBody(solid(boxShape(Vec3(0.2, 0.2, 0.2)), 2.0, Vec3(0.0, 0.0, 0.1)));
  const double dt = 1.0 / 60.0;
  for (int i = 0; i < 300; ++i) backend.step(dt);  // 5 s at rest
  EXPECT_LT(backend.state(id).linearVelocity.norm(), 1e-6);
  backend.addForceAtPoint(id, Vec3(4.0, 0.0, 0.0), backend.state(id).com);
  backend.step(dt);
  EXPECT_NEAR(backend.state(id).linearVelocity.x(), 4.0 / 2.0 * dt, 1e-9);
}

TEST(BulletBackend, OffersHingeAndFixedJoints) {
  BulletBackend backend;
  EXPECT_TRUE(backend.capabilities().hingeJoints);
  EXPECT_TRUE(backend.capabilities().fixedJoints);
}

// A door spinning at 6 rad/s on a hinge to the world at dt = 1/60 s, its principal axes and COM
// away from the reference frame: the joint's own ERP (kJointErp, as for ball joints) keeps the
// second-order drift of the anchor to 2.9 mm over 2 s; Bullet's default ERP of 0.2 lets it
// open by 9.8 mm.
TEST(BulletBackend, HingeDriftIsSmallAtGameTimeStep) {
  BulletBackend backend;
  BodyDesc door = solid(boxShape(Vec3(0.8, 0.05, 1.0)), 2.0, Vec3(0.4, 0.0, 1.0));
  door.inertia = fullInertia();
  door.comOffset = Vec3(0.05, 0.0, -0.1);
  door.orientation = someOrientation();
  const Vec3 anchor(0.0, 0.0, 1.0);
  const Vec3 axis = Vec3(0.2, 0.3, 1.0).normalized();
  door.angularVelocity = 6.0 * axis;
  door.linearVelocity =
      door.angularVelocity.cross(door.position + door.orientation * door.comOffset - anchor);
  const BodyId id = backend.createBody(door);
  backend.createHingeJoint(id, BodyId{}, anchor, axis, std::nullopt);
  const BodyPoint onDoor(door, anchor);
  const Vec3 axisInDoor = door.orientation.conjugate() * axis;
  double gap = 0.0, tilt = 0.0;
  for (int i = 0; i < 120; ++i) {
    backend.step(1.0 / 60.0);
    const BodyState s = backend.state(id);
    gap = std::max(gap, (onDoor.at(s) - anchor).norm());
    const Vec3 now = s.orientation * axisInDoor;
    tilt = std::max(tilt, std::atan2(now.cross(axis).norm(), now.dot(axis)));
  }
  EXPECT_LT(gap, 4e-3);
  EXPECT_LT(tilt, 1e-3);
}

// A welded pair tumbling in zero gravity at dt = 1/60 s: the fixed joint's locked axes take the
// joints' ERP (set per axis: Bullet's 6-DOF constraint ignores axis -1), which keeps the drift
// of the relative position to 1.7 mm over 2 s; with the world's ERP of 0.2 it is 6.4 mm.
TEST(BulletBackend, FixedJointDriftIsSmallAtGameTimeStep) {
  BulletBackend backend;
  backend.setGravity(Vec3::Zero());
  BodyDesc a = solid(boxShape(Vec3(0.6, 0.2, 0.1)), 2.0, Vec3(0.0, 0.0, 1.0));
  BodyDesc b = solid(boxShape(Vec3(0.2, 0.2, 0.2)), 0.5, Vec3(0.5, 0.0, 1.0));
  b.inertia = fullInertia();
  b.comOffset = Vec3(0.0, 0.05, 0.0);
  const Vec3 spin(1.0, 4.0, 2.0);
  const Vec3 center = (2.0 * a.position + 0.5 * (b.position + b.comOffset)) / 2.5;
  a.angularVelocity = b.angularVelocity = spin;
  a.linearVelocity = spin.cross(a.position - center);
  b.linearVelocity = spin.cross(b.position + b.comOffset - center);
  const BodyId ia = backend.createBody(a);
  const BodyId ib = backend.createBody(b);
  backend.createFixedJoint(ia, ib);
  const BodyPoint bInA(a, b.position);
  double gap = 0.0, twist = 0.0;
  for (int i = 0; i < 120; ++i) {
    backend.step(1.0 / 60.0);
    const BodyState sa = backend.state(ia), sb = backend.state(ib);
    gap = std::max(gap, (bInA.at(sa) - sb.position).norm());
    twist = std::max(twist, sa.orientation.angularDistance(sb.orientation));
  }
  EXPECT_LT(gap, 3e-3);
  EXPECT_LT(twist, 1e-3);
}

// A hinge stop has no restitution (relaxation factor 0, which Bullet's hinge uses as a
// restitution); its position correction (stop ERP 0.05 of the overshoot per step, the overshoot
// being below one step's turn) sends a door thrown into it back at no more than 5 % of its impact
// speed. Bullet's defaults (softness 0.9, bias 0.3, relaxation 1) return it at about 30 %.
TEST(BulletBackend, HingeStopReturnsAtMostFivePercentOfTheImpactSpeed) {
  for (const double spin : {3.0, -3.0}) {
    BulletBackend backend;
    backend.setGravity(Vec3::Zero());
    BodyDesc door = solid(boxShape(Vec3(0.8, 0.04, 1.0)), 1.0, Vec3(0.4, 0.0, 1.0));
    door.angularVelocity = Vec3(0.0, 0.0, spin);
    door.linearVelocity = door.angularVelocity.cross(Vec3(0.4, 0.0, 0.0));
    const BodyId id = backend.createBody(door);
    backend.createHingeJoint(id, BodyId{}, Vec3(0.0, 0.0, 1.0), Vec3::UnitZ(),
                             HingeLimits{-0.5, 0.3});
    for (int i = 0; i < 300; ++i) backend.step(0.002);
    const double after = backend.state(id).angularVelocity.z();
    EXPECT_LT(after * spin, 0.0) << "spin " << spin << ": not sent back";
    EXPECT_LE(std::abs(after), 0.05 * std::abs(spin)) << "spin " << spin;
  }
}

// --- Native handles and game objects -----------------------------------------------------------

Vec3 fromBt(const btVector3& v) { return Vec3(v.x(), v.y(), v.z()); }

// A game's own ball: its shape and rigid body, never deactivated, at `position` (m).
struct GameBall {
  btSphereShape shape;
  std::unique_ptr<btRigidBody> body;
  GameBall(double mass, double radius, const Vec3& position) : shape(radius) {
    btVector3 inertia(0, 0, 0);
    shape.calculateLocalInertia(mass, inertia);
    btRigidBody::btRigidBodyConstructionInfo info(mass, nullptr, &shape, inertia);
    info.m_startWorldTransform.setOrigin(btVector3(position.x(), position.y(), position.z()));
    body = std::make_unique<btRigidBody>(info);
    body->setActivationState(DISABLE_DEACTIVATION);
  }
};

TEST(BulletBackend, NativeHandlesAreTheLiveWorld) {
  BulletBackend bullet;
  const BodyId ball = bullet.createBody(solid(sphereShape(0.1), 1.0, Vec3(0, 0, 10)));
  BodyDesc d = solid(boxShape(Vec3(0.2, 0.3, 0.4)), 2.0, Vec3(5, 0, 10));
  d.inertia = fullInertia();
  d.comOffset = Vec3(0.05, 0.0, -0.1);
  d.orientation = someOrientation();
  const BodyId box = bullet.createBody(d);
  BodyDesc wall = solid(boxShape(Vec3(1, 1, 1)), 1.0, Vec3(50, 0, 0));
  wall.isStatic = true;
  const BodyId w = bullet.createBody(wall);
  EXPECT_EQ(bullet.world().getNumCollisionObjects(), 3);
  // The rigid body sits at the COM, turned into the principal axes: R_body = R_ref * R_p, and
  // R_p^T I R_p is diagonal with the local inertia on its diagonal.
  const btRigidBody& rb = bullet.rigidBody(box);
  EXPECT_TRUE(rb.isInWorld());
  expectVecNear(fromBt(rb.getCenterOfMassPosition()), bullet.state(box).com, 1e-12, "COM");
  btQuaternion basis;
  rb.getCenterOfMassTransform().getBasis().getRotation(basis);
  const Mat3 rp = (d.orientation.conjugate() * Quat(basis.w(), basis.x(), basis.y(), basis.z()))
                      .toRotationMatrix();
  const Mat3 diagonal = rp.transpose() * d.inertia * rp;
  const Vec3 moments = Vec3(1.0, 1.0, 1.0).cwiseQuotient(fromBt(rb.getInvInertiaDiagLocal()));
  EXPECT_LT((diagonal - Mat3(moments.asDiagonal())).norm(), 1e-12);
  EXPECT_EQ(bullet.rigidBody(w).getInvMass(), 0.0);
  // A game ball far from gale's falls like any Bullet body, and gale's ball moves exactly as in
  // a world without it.
  GameBall game(2.0, 0.2, Vec3(0, 20, 10));
  bullet.world().addRigidBody(game.body.get());
  BulletBackend alone;
  const BodyId aloneBall = alone.createBody(solid(sphereShape(0.1), 1.0, Vec3(0, 0, 10)));
  for (int i = 0; i < 100; ++i) {
    bullet.step(0.01);
    alone.step(0.01);
  }
  EXPECT_NEAR(game.body->getLinearVelocity().z(), -kG * 1.0, 1e-9);
  EXPECT_EQ(bullet.state(ball).com, alone.state(aloneBall).com);
  EXPECT_EQ(bullet.state(ball).linearVelocity, alone.state(aloneBall).linearVelocity);
  bullet.removeBody(ball);
  EXPECT_THROW(bullet.rigidBody(ball), std::invalid_argument);
  EXPECT_EQ(bullet.world().getNumCollisionObjects(), 3);  // box, wall, the game's ball
  // The game's rule: its objects leave the world before they are deleted (here, before the
  // backend, which they do not outlive).
  bullet.world().removeRigidBody(game.body.get());
}

TEST(BulletBackend, GameObjectsMayOutliveTheBackend) {
  // The game's balls are declared first, so they outlive the backend, and are still in its world
  // when it goes: the backend must neither delete nor touch them afterwards (the sanitizer build
  // checks). One rests on a static gale block; the other hangs from a gale ball by a game
  // constraint, which removing the gale ball takes out of the world (without deleting it), so
  // the game ball then falls freely: v = v0 - g t exactly.
  GameBall resting(1.0, 0.1, Vec3(0, 0, 0.5));
  GameBall hanging(1.0, 0.1, Vec3(3, 0, 4));
  std::unique_ptr<btPoint2PointConstraint> rope;
  {
    BulletBackend bullet;
    BodyDesc block = solid(boxShape(Vec3(1, 1, 0.2)), 1.0, Vec3::Zero());
    block.isStatic = true;
    bullet.createBody(block);
    const BodyId top = bullet.createBody(solid(sphereShape(0.1), 1.0, Vec3(3, 0, 5)));
    bullet.createBallJoint(top, BodyId{}, Vec3(3, 0, 5.5));
    btDiscreteDynamicsWorld& world = bullet.world();
    world.addRigidBody(resting.body.get());
    world.addRigidBody(hanging.body.get());
    rope = std::make_unique<btPoint2PointConstraint>(*hanging.body, bullet.rigidBody(top),
                                                     btVector3(0, 0, 0.5), btVector3(0, 0, -0.5));
    world.addConstraint(rope.get(), /*disableCollisionsBetweenLinkedBodies=*/true);
    for (int i = 0; i < 120; ++i) bullet.step(1.0 / 120.0);
    EXPECT_NEAR(resting.body->getCenterOfMassPosition().z(), 0.2, 2e-3);  // on the block's top
    EXPECT_LT(fromBt(resting.body->getLinearVelocity()).norm(), 0.05);
    EXPECT_NEAR(hanging.body->getCenterOfMassPosition().z(), 4.0, 1e-3);  // held by the rope
    EXPECT_EQ(world.getNumConstraints(), 2);
    bullet.removeBody(top);
    EXPECT_EQ(world.getNumConstraints(), 0);
    EXPECT_EQ(hanging.body->getNumConstraintRefs(), 0);
    const double v0 = hanging.body->getLinearVelocity().z();
    for (int i = 0; i < 50; ++i) bullet.step(0.01);
    EXPECT_NEAR(hanging.body->getLinearVelocity().z(), v0 - kG * 0.5, 1e-9);
  }
  // The world is gone; the game's objects are intact and only the game's to delete.
  EXPECT_EQ(resting.body->getBroadphaseHandle(), nullptr);
  EXPECT_NEAR(resting.body->getCenterOfMassPosition().z(), 0.2, 2e-3);
}

}  // namespace
}  // namespace gale
