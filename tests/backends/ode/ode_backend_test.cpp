// Adapter-specific tests of the ODE backend against analytic references.

#include "gale/ode/ode_backend.h"

#include <gtest/gtest.h>
#include <ode/ode.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

namespace gale {
namespace {

constexpr double kG = 9.81;

// Inertia (kg m^2) of a uniform solid sphere about its centre.
Mat3 sphereInertia(double mass, double r) { return Mat3::Identity() * (0.4 * mass * r * r); }

// Inertia (kg m^2) of a uniform box with full sizes s about its centre, box axes.
Mat3 boxInertia(double mass, const Vec3& s) {
  return Vec3(s.y() * s.y() + s.z() * s.z(), s.x() * s.x() + s.z() * s.z(),
              s.x() * s.x() + s.y() * s.y())
             .asDiagonal() *
         (mass / 12.0);
}

// A non-diagonal symmetric positive definite inertia tensor (kg m^2).
Mat3 skewedInertia() {
  Mat3 I;
  I << 0.30, 0.05, -0.02,  //
      0.05, 0.20, 0.03,    //
      -0.02, 0.03, 0.25;
  return I;
}

BodyDesc sphereBody(double radius, double mass, const Vec3& position) {
  BodyDesc d;
  d.shape.type = ShapeType::Sphere;
  d.shape.radius = radius;
  d.mass = mass;
  d.inertia = sphereInertia(mass, radius);
  d.position = position;
  return d;
}

BodyDesc boxBody(const Vec3& size, double mass, const Vec3& position) {
  BodyDesc d;
  d.shape.type = ShapeType::Box;
  d.shape.size = size;
  d.mass = mass;
  d.inertia = boxInertia(mass, size);
  d.position = position;
  return d;
}

// World position of a point given in a body's reference frame.
Vec3 toWorld(const BodyState& s, const Vec3& local) { return s.position + s.orientation * local; }

// Point of the body reference frame that is at `world` in state s.
Vec3 toLocal(const BodyState& s, const Vec3& world) {
  return s.orientation.conjugate() * (world - s.position);
}

void expectNear(const Vec3& actual, const Vec3& expected, double tol, const char* what) {
  EXPECT_LE((actual - expected).norm(), tol)
      << what << ": got (" << actual.transpose() << "), want (" << expected.transpose() << ")";
}

// Angle (rad) between two rotations, insensitive to the quaternion sign.
double angleBetween(const Quat& a, const Quat& b) { return a.angularDistance(b); }

TEST(OdeBackend, NameAndCapabilities) {
  OdeBackend ode;
  EXPECT_EQ(ode.name(), "ode");
  const BackendCapabilities c = ode.capabilities();
  EXPECT_TRUE(c.ground);
  EXPECT_TRUE(c.ballJoints);
  EXPECT_TRUE(c.bodyContacts);
  EXPECT_EQ(ode.bodyCount(), 0u);
}

TEST(OdeBackend, IdsAreConsecutive) {
  OdeBackend ode;
  for (std::uint32_t i = 0; i < 4; ++i) {
    BodyDesc d = sphereBody(0.1, 1.0, Vec3(2.0 * i, 0.0, 1.0));
    d.isStatic = (i == 2);
    EXPECT_EQ(ode.createBody(d).index, i);
  }
  EXPECT_EQ(ode.createBallJoint(BodyId{0}, BodyId{1}, Vec3(1.0, 0.0, 1.0)).index, 0u);
  EXPECT_EQ(ode.createBallJoint(BodyId{3}, BodyId{}, Vec3(6.0, 0.0, 2.0)).index, 1u);
  EXPECT_EQ(ode.bodyCount(), 4u);
  EXPECT_EQ(ode.jointCount(), 2u);
}

TEST(OdeBackend, StatesBeforeAnyStepEqualTheCreationPose) {
  OdeBackend ode;
  BodyDesc d = boxBody(Vec3(0.4, 0.3, 0.2), 2.0, Vec3(1.0, -2.0, 3.0));
  d.inertia = skewedInertia();
  d.comOffset = Vec3(0.1, -0.05, 0.2);
  d.orientation = Quat(Eigen::AngleAxisd(0.7, Vec3(1.0, 2.0, -0.5).normalized()));
  d.linearVelocity = Vec3(0.5, -1.5, 2.0);
  d.angularVelocity = Vec3(-3.0, 0.25, 1.0);
  d.shape.center = Vec3(0.0, 0.0, 0.1);
  d.shape.orientation = Quat(Eigen::AngleAxisd(0.3, Vec3::UnitZ()));
  BodyDesc s = d;
  s.isStatic = true;
  s.position = Vec3(-4.0, 1.0, 0.5);

  const BodyId dyn = ode.createBody(d);
  const BodyId fixed = ode.createBody(s);

  const BodyState a = ode.state(dyn);
  expectNear(a.position, d.position, 1e-12, "position");
  EXPECT_LE(angleBetween(a.orientation, d.orientation), 1e-12);
  expectNear(a.com, d.position + d.orientation * d.comOffset, 1e-12, "com");
  expectNear(a.linearVelocity, d.linearVelocity, 1e-12, "linear velocity");
  expectNear(a.angularVelocity, d.angularVelocity, 1e-12, "angular velocity");

  const BodyState b = ode.state(fixed);
  expectNear(b.position, s.position, 1e-12, "static position");
  EXPECT_LE(angleBetween(b.orientation, s.orientation), 1e-12);
  expectNear(b.com, s.position + s.orientation * s.comOffset, 1e-12, "static com");
  expectNear(b.linearVelocity, Vec3::Zero(), 0.0, "static linear velocity");
  expectNear(b.angularVelocity, Vec3::Zero(), 0.0, "static angular velocity");

  std::vector<BodyState> all(ode.bodyCount());
  ode.readStates(all);
  expectNear(all[0].position, a.position, 0.0, "readStates position");
  expectNear(all[0].com, a.com, 0.0, "readStates com");
  expectNear(all[0].angularVelocity, a.angularVelocity, 0.0, "readStates angular velocity");
  expectNear(all[1].com, b.com, 0.0, "readStates static com");
}

// ODE integrates semi-implicit (symplectic) Euler: v += g dt, then x += v dt. After n steps
// v = v0 + n g dt and x = x0 + n dt v0 + g dt^2 n (n + 1) / 2, exactly.
TEST(OdeBackend, FreeFallIsSemiImplicitEuler) {
  OdeBackend ode;
  const Vec3 x0(1.0, -2.0, 50.0);
  const Vec3 v0(1.0, 2.0, 3.0);
  BodyDesc d = sphereBody(0.1, 0.7, x0);
  d.linearVelocity = v0;
  d.comOffset = Vec3(0.0, 0.02, -0.03);  // Must not matter for the COM motion.
  const BodyId id = ode.createBody(d);
  const Vec3 com0 = ode.state(id).com;
  const Vec3 g(0.0, 0.0, -kG);
  const double dt = 0.01;
  const int n = 100;
  for (int i = 0; i < n; ++i) ode.step(dt);
  const BodyState s = ode.state(id);
  expectNear(s.linearVelocity, v0 + n * dt * g, 1e-12, "velocity");
  expectNear(s.com, com0 + n * dt * v0 + g * (dt * dt * n * (n + 1) / 2.0), 1e-12, "com");
  expectNear(s.angularVelocity, Vec3::Zero(), 0.0, "angular velocity");
}

TEST(OdeBackend, GravityIsSettable) {
  OdeBackend ode;
  ode.setGravity(Vec3(1.0, -2.0, 0.0));
  const BodyId id = ode.createBody(sphereBody(0.1, 3.0, Vec3::Zero()));
  for (int i = 0; i < 10; ++i) ode.step(0.1);
  expectNear(ode.state(id).linearVelocity, Vec3(1.0, -2.0, 0.0), 1e-12, "velocity");
}

// A body spinning about a principal axis in zero gravity: its COM stays put while the reference
// origin, 0.5 m from the COM, circles it at angle w t (finite rotation mode makes the angle exact).
TEST(OdeBackend, ComOffsetIsHonouredBySpinningBody) {
  OdeBackend ode;
  ode.setGravity(Vec3::Zero());
  BodyDesc d = boxBody(Vec3(0.2, 0.4, 1.0), 1.0, Vec3(3.0, 4.0, 5.0));
  d.inertia = Vec3(0.1, 0.2, 0.3).asDiagonal();
  d.comOffset = Vec3(0.0, 0.0, 0.5);
  d.shape.center = Vec3(0.0, 0.0, 0.5);
  const double w = 2.0;
  d.angularVelocity = Vec3(w, 0.0, 0.0);
  const BodyId id = ode.createBody(d);
  const Vec3 com = d.position + d.comOffset;
  const double dt = 0.01;
  for (int i = 1; i <= 200; ++i) {
    ode.step(dt);
    const BodyState s = ode.state(id);
    ASSERT_LE((s.com - com).norm(), 1e-12) << "step " << i;
    ASSERT_NEAR((s.position - s.com).norm(), 0.5, 1e-12) << "step " << i;
    const Quat expected(Eigen::AngleAxisd(w * dt * i, Vec3::UnitX()));
    ASSERT_LE((s.position - (com - expected * d.comOffset)).norm(), 1e-9) << "step " << i;
    ASSERT_LE(angleBetween(s.orientation, expected), 1e-9) << "step " << i;
  }
  // The origin really travelled around the COM (half a turn and more after 2 s at 2 rad/s).
  EXPECT_GT(ode.state(id).position.z(), com.z());
}

// A full (non-diagonal) inertia tensor in free flight: L = R I R^T w is conserved.
TEST(OdeBackend, FullInertiaTensorConservesAngularMomentum) {
  OdeBackend ode;
  ode.setGravity(Vec3::Zero());
  BodyDesc d = boxBody(Vec3(0.5, 0.4, 0.3), 2.0, Vec3::Zero());
  d.inertia = skewedInertia();
  d.orientation = Quat(Eigen::AngleAxisd(0.4, Vec3(0.3, -1.0, 0.2).normalized()));
  d.angularVelocity = Vec3(1.0, 2.0, 0.5);
  d.comOffset = Vec3(0.05, 0.0, -0.1);
  const BodyId id = ode.createBody(d);
  auto momentum = [&](const BodyState& s) {
    const Mat3 R = s.orientation.toRotationMatrix();
    return Vec3(R * d.inertia * R.transpose() * s.angularVelocity);
  };
  auto energy = [&](const BodyState& s) {
    const Mat3 R = s.orientation.toRotationMatrix();
    return 0.5 * s.angularVelocity.dot(R * d.inertia * R.transpose() * s.angularVelocity);
  };
  const Vec3 L0 = momentum(ode.state(id));
  const double E0 = energy(ode.state(id));
  double maxTurn = 0.0;
  for (int i = 0; i < 1000; ++i) {
    ode.step(1e-3);
    const BodyState s = ode.state(id);
    ASSERT_LE((momentum(s) - L0).norm(), 2e-3 * L0.norm()) << "step " << i;
    const double cosTurn = s.angularVelocity.normalized().dot(d.angularVelocity.normalized());
    maxTurn = std::max(maxTurn, std::acos(std::clamp(cosTurn, -1.0, 1.0)));
  }
  EXPECT_NEAR(energy(ode.state(id)), E0, 2e-3 * E0);
  // The body tumbles (w is not along a principal axis), so conservation is not trivial.
  EXPECT_GT(maxTurn, 0.1);
}

// A pure couple from rest gives d(omega)/dt = I_world^-1 tau and no linear acceleration.
TEST(OdeBackend, TorqueCoupleGivesInverseInertiaTimesTorque) {
  OdeBackend ode;
  ode.setGravity(Vec3::Zero());
  BodyDesc d = boxBody(Vec3(0.5, 0.4, 0.3), 2.0, Vec3(1.0, 2.0, 3.0));
  d.inertia = skewedInertia();
  d.orientation = Quat(Eigen::AngleAxisd(1.1, Vec3(1.0, 1.0, 0.0).normalized()));
  d.comOffset = Vec3(0.1, 0.2, -0.1);
  const BodyId id = ode.createBody(d);
  const BodyState s0 = ode.state(id);
  const Vec3 r(0.1, -0.2, 0.05);
  const Vec3 F(3.0, 1.0, -2.0);
  ode.addForces(std::vector<AppliedForce>{{id, F, s0.com + r}, {id, -F, s0.com - r}});
  const double dt = 0.01;
  ode.step(dt);
  const Mat3 R = d.orientation.toRotationMatrix();
  const Mat3 Iworld = R * d.inertia * R.transpose();
  const Vec3 tau = 2.0 * r.cross(F);
  const Vec3 expected = dt * Iworld.inverse() * tau;
  const BodyState s1 = ode.state(id);
  expectNear(s1.angularVelocity, expected, 1e-12 * expected.norm(), "angular velocity");
  expectNear(s1.linearVelocity, Vec3::Zero(), 1e-12, "linear velocity");
  expectNear(s1.com, s0.com, 1e-12, "com");
  // A diagonal-only inertia would give a clearly different answer.
  const Mat3 diag = Iworld.diagonal().asDiagonal();
  EXPECT_GT((dt * diag.inverse() * tau - expected).norm(), 0.05 * expected.norm());
}

// One force off the COM: dv = dt F / m and dw = dt I^-1 (r x F), for that step only.
TEST(OdeBackend, ForceAtPointProducesTorqueForOneStepOnly) {
  OdeBackend ode;
  ode.setGravity(Vec3::Zero());
  BodyDesc d = boxBody(Vec3(0.5, 0.4, 0.3), 1.5, Vec3(-1.0, 0.5, 2.0));
  d.inertia = skewedInertia();
  d.orientation = Quat(Eigen::AngleAxisd(-0.6, Vec3(0.2, 0.5, 1.0).normalized()));
  d.comOffset = Vec3(0.0, 0.1, 0.2);
  const BodyId id = ode.createBody(d);
  const BodyState s0 = ode.state(id);
  const Vec3 r(0.25, 0.1, -0.15);
  const Vec3 F(-1.0, 4.0, 2.0);
  // Two half forces in two calls: they accumulate.
  ode.addForceAtPoint(id, 0.5 * F, s0.com + r);
  ode.addForceAtPoint(id, 0.5 * F, s0.com + r);
  const double dt = 0.02;
  ode.step(dt);
  const Mat3 R = d.orientation.toRotationMatrix();
  const Vec3 dw = dt * (R * d.inertia * R.transpose()).inverse() * r.cross(F);
  const Vec3 dv = dt * F / d.mass;
  const BodyState s1 = ode.state(id);
  expectNear(s1.linearVelocity, dv, 1e-12, "linear velocity");
  expectNear(s1.angularVelocity, dw, 1e-12, "angular velocity");
  expectNear(s1.com, s0.com + dt * dv, 1e-12, "com");

  // No force next step: the linear velocity stays (the accumulators were cleared).
  ode.step(dt);
  expectNear(ode.state(id).linearVelocity, dv, 1e-12, "linear velocity after a free step");
}

TEST(OdeBackend, ForcesOnStaticBodiesAreIgnored) {
  OdeBackend ode;
  BodyDesc d = boxBody(Vec3(1.0, 1.0, 1.0), 1.0, Vec3(0.0, 0.0, 2.0));
  d.isStatic = true;
  const BodyId id = ode.createBody(d);
  ode.addForceAtPoint(id, Vec3(100.0, 0.0, 0.0), Vec3(0.0, 0.5, 2.0));
  ode.step(0.01);
  expectNear(ode.state(id).position, d.position, 0.0, "position");
}

// A double pendulum (links jointed to the world and to each other) swinging for 2 s: each joint's
// anchor, followed on both sides through the reported reference pose, stays together. The drift
// of a velocity-level joint is O(dt^2) per step (~1 cm at dt = 1/60 s for these 4 m/s swings,
// ERP 0.2), so this uses dt = 2 ms.
TEST(OdeBackend, BallJointsKeepTheirAnchors) {
  OdeBackend ode;
  const Vec3 anchor0(0.0, 0.0, 3.0);
  const Vec3 anchor1(1.0, 0.0, 3.0);
  BodyDesc link1 = boxBody(Vec3(1.0, 0.1, 0.1), 1.0, Vec3(0.0, 0.0, 3.0));
  link1.shape.center = Vec3(0.5, 0.0, 0.0);  // Pivot at one end, like a scene file's.
  link1.comOffset = Vec3(0.4, 0.0, 0.0);
  link1.inertia = boxInertia(1.0, link1.shape.size);
  BodyDesc link2 = boxBody(Vec3(1.0, 0.1, 0.1), 0.5, Vec3(1.0, 0.0, 3.0));
  link2.shape.center = Vec3(0.5, 0.0, 0.0);
  link2.comOffset = Vec3(0.5, 0.0, 0.0);
  link2.inertia = boxInertia(0.5, link2.shape.size);
  link2.angularVelocity = Vec3(0.0, 0.0, 1.0);  // Out of plane, so the motion is 3-D.
  const BodyId a = ode.createBody(link1);
  const BodyId b = ode.createBody(link2);
  // The joint's body order must not matter: the second one lists the world side first.
  ode.createBallJoint(a, BodyId{}, anchor0);
  ode.createBallJoint(b, a, anchor1);

  const Vec3 a0 = toLocal(ode.state(a), anchor0);
  const Vec3 a1 = toLocal(ode.state(a), anchor1);
  const Vec3 b1 = toLocal(ode.state(b), anchor1);
  double maxGap = 0.0;
  double lowest = 10.0;
  for (int i = 0; i < 1000; ++i) {
    ode.step(0.002);
    const BodyState sa = ode.state(a);
    const BodyState sb = ode.state(b);
    maxGap = std::max(maxGap, (toWorld(sa, a0) - anchor0).norm());
    maxGap = std::max(maxGap, (toWorld(sa, a1) - toWorld(sb, b1)).norm());
    lowest = std::min(lowest, sb.com.z());
  }
  EXPECT_LT(maxGap, 1e-3);
  EXPECT_LT(lowest, 1.8);  // It really swung down.
}

// A joint to a static body holds the dynamic one to the world at the anchor.
TEST(OdeBackend, BallJointToStaticBodyHoldsToTheWorld) {
  OdeBackend ode;
  BodyDesc post = boxBody(Vec3(0.1, 0.1, 2.0), 1.0, Vec3(0.0, 0.0, 1.0));
  post.isStatic = true;
  const BodyId fixed = ode.createBody(post);
  BodyDesc bob = sphereBody(0.1, 1.0, Vec3(0.8, 0.0, 2.0));
  const BodyId moving = ode.createBody(bob);
  const Vec3 anchor(0.0, 0.0, 2.0);
  ode.createBallJoint(fixed, moving, anchor);
  const Vec3 local = toLocal(ode.state(moving), anchor);
  double maxGap = 0.0, lowest = bob.position.z();
  for (int i = 0; i < 1000; ++i) {
    ode.step(0.002);
    maxGap = std::max(maxGap, (toWorld(ode.state(moving), local) - anchor).norm());
    lowest = std::min(lowest, ode.state(moving).com.z());
  }
  EXPECT_LT(maxGap, 1e-3);
  // It swung down (through the post: a body does not collide with a static body it is
  // jointed to) to about 0.8 m below the anchor.
  EXPECT_LT(lowest, 1.3);
  expectNear(ode.state(fixed).position, post.position, 0.0, "static post");
}

// Jointed bodies do not collide: two overlapping spheres joined at their common centre stay put.
TEST(OdeBackend, JointedBodiesDoNotCollide) {
  OdeBackend ode;
  ode.setGravity(Vec3::Zero());
  const BodyId a = ode.createBody(sphereBody(0.5, 1.0, Vec3(0.0, 0.0, 1.0)));
  const BodyId b = ode.createBody(sphereBody(0.5, 1.0, Vec3(0.4, 0.0, 1.0)));
  const BodyId c = ode.createBody(sphereBody(0.5, 1.0, Vec3(0.0, 5.0, 1.0)));
  const BodyId e = ode.createBody(sphereBody(0.5, 1.0, Vec3(0.4, 5.0, 1.0)));
  ode.createBallJoint(a, b, Vec3(0.2, 0.0, 1.0));
  for (int i = 0; i < 20; ++i) ode.step(0.01);
  EXPECT_LT(ode.state(a).linearVelocity.norm(), 1e-9);
  EXPECT_LT(ode.state(b).linearVelocity.norm(), 1e-9);
  // The same pair without a joint is pushed apart.
  EXPECT_GT((ode.state(e).com - ode.state(c).com).norm(), 0.45);
}

TEST(OdeBackend, SphereComesToRestOnTheGround) {
  OdeBackend ode;
  ode.setGround(GroundDesc{});
  const double r = 0.1;
  const BodyId id = ode.createBody(sphereBody(r, 1.0, Vec3(0.0, 0.0, 0.5)));
  for (int i = 0; i < 100; ++i) ode.step(0.01);
  const BodyState s = ode.state(id);
  EXPECT_NEAR(s.com.z(), r, 5e-4);
  EXPECT_LT(s.linearVelocity.norm(), 1e-3);
  EXPECT_NEAR(s.com.x(), 0.0, 1e-9);
}

// Shapes offset from the reference frame, including the cylinder's axis: each rests on a raised
// ground plane with the expected pose.
TEST(OdeBackend, ShapeOffsetsAndAxesRestOnTheGround) {
  OdeBackend ode;
  const double h = 0.3;
  ode.setGround(GroundDesc{h, 0.8, 0.0});

  // Box, pivot at the centre of its base (3ds max), COM below the centroid.
  BodyDesc box = boxBody(Vec3(1.0, 0.6, 0.2), 2.0, Vec3(0.0, 0.0, h + 0.05));
  box.shape.center = Vec3(0.0, 0.0, 0.1);
  box.comOffset = Vec3(0.0, 0.0, 0.06);
  // Cylinder standing, pivot at the centre of its base.
  BodyDesc standing;
  standing.shape.type = ShapeType::Cylinder;
  standing.shape.radius = 0.15;
  standing.shape.length = 0.5;
  standing.shape.center = Vec3(0.0, 0.0, 0.25);
  standing.comOffset = standing.shape.center;
  standing.mass = 1.0;
  standing.inertia = Vec3(0.026, 0.026, 0.011).asDiagonal();
  standing.position = Vec3(3.0, 0.0, h + 0.05);
  // The same cylinder lying along the reference x axis (its shape is turned, the body is not).
  BodyDesc lying = standing;
  lying.shape.center = Vec3::Zero();
  lying.comOffset = Vec3::Zero();
  lying.shape.orientation = Quat(Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitY()));
  lying.inertia = Vec3(0.011, 0.026, 0.026).asDiagonal();
  lying.position = Vec3(6.0, 0.0, h + 0.2);
  // A long box turned by its shape orientation: its 1 m side points along the reference y.
  BodyDesc turned = boxBody(Vec3(0.2, 0.3, 1.0), 1.0, Vec3(9.0, 0.0, h + 0.2));
  turned.shape.orientation = Quat(Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitX()));
  turned.inertia = boxInertia(1.0, Vec3(0.2, 1.0, 0.3));

  const BodyId ids[] = {ode.createBody(box), ode.createBody(standing), ode.createBody(lying),
                        ode.createBody(turned)};
  for (int i = 0; i < 100; ++i) ode.step(0.01);
  const double tol = 1e-3;
  const BodyState sBox = ode.state(ids[0]);
  EXPECT_NEAR(sBox.position.z(), h, tol);
  EXPECT_LT(angleBetween(sBox.orientation, Quat::Identity()), 1e-3);
  const BodyState sStanding = ode.state(ids[1]);
  EXPECT_NEAR(sStanding.position.z(), h, tol);
  EXPECT_LT(angleBetween(sStanding.orientation, Quat::Identity()), 1e-3);
  const BodyState sLying = ode.state(ids[2]);
  EXPECT_NEAR(sLying.com.z(), h + 0.15, tol);
  EXPECT_NEAR(std::abs((sLying.orientation * Vec3::UnitZ()).z()), 1.0, 1e-3);
  const BodyState sTurned = ode.state(ids[3]);
  EXPECT_NEAR(sTurned.com.z(), h + 0.15, tol);
  for (BodyId id : ids) EXPECT_LT(ode.state(id).linearVelocity.norm(), 1e-2);
}

// The ground's restitution: a ball dropped from 1.25 m leaves the ground at e times its impact
// speed (5 m/s with g = 10, up to one step of gravity).
TEST(OdeBackend, GroundRestitutionBounces) {
  OdeBackend ode;
  ode.setGravity(Vec3(0.0, 0.0, -10.0));
  const double e = 0.6;
  ode.setGround(GroundDesc{0.0, 0.5, e});
  const double r = 0.1;
  const BodyId id = ode.createBody(sphereBody(r, 1.0, Vec3(0.0, 0.0, 1.25 + r)));
  double impact = 0.0;
  double rebound = 0.0;
  for (int i = 0; i < 1000 && rebound <= 0.0; ++i) {  // The fall takes 0.5 s = 500 steps.
    const double before = ode.state(id).linearVelocity.z();
    ode.step(0.001);
    const double after = ode.state(id).linearVelocity.z();
    if (before < 0.0 && after > 0.0) {
      impact = -before;
      rebound = after;
    }
  }
  ASSERT_GT(impact, 4.9);
  EXPECT_NEAR(rebound, e * impact, 0.05 * impact);
}

// The ground's friction with a friction pyramid proportional to the normal force: a box sliding at
// v0 stops after v0^2 / (2 mu g).
TEST(OdeBackend, GroundFrictionStopsASlidingBox) {
  OdeBackend ode;
  const double mu = 0.4;
  ode.setGround(GroundDesc{0.0, mu, 0.0});
  BodyDesc d = boxBody(Vec3(0.4, 0.4, 0.2), 3.0, Vec3(0.0, 0.0, 0.1));
  const double v0 = 2.0;
  d.linearVelocity = Vec3(v0, 0.0, 0.0);
  const BodyId id = ode.createBody(d);
  for (int i = 0; i < 100; ++i) ode.step(0.01);  // 1 s; it stops after 0.51 s.
  const BodyState s = ode.state(id);
  EXPECT_LT(s.linearVelocity.norm(), 1e-3);
  EXPECT_NEAR(s.com.x(), v0 * v0 / (2.0 * mu * kG), 0.02);
  EXPECT_NEAR(s.com.y(), 0.0, 1e-6);
}

// A static, rotated platform never moves and carries what lands on it; dynamic bodies collide.
TEST(OdeBackend, StaticBodyDoesNotMoveAndSupportsOthers) {
  OdeBackend ode;
  ode.setGround(GroundDesc{});
  BodyDesc platform = boxBody(Vec3(0.4, 2.0, 2.0), 1.0, Vec3(0.0, 0.0, 0.0));
  platform.isStatic = true;
  // Turned a quarter about y, it is 2 x 2 x 0.4 m; local x points down (world -z), so the
  // pivot is on the top face, at z = 0.4.
  platform.orientation = Quat(Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitY()));
  platform.shape.center = Vec3(0.2, 0.0, 0.0);
  platform.position = Vec3(0.0, 0.0, 0.4);
  platform.comOffset = Vec3(0.2, 0.0, 0.0);
  const BodyId fixed = ode.createBody(platform);
  // A box resting on the platform and a sphere dropped onto the box.
  const BodyId box = ode.createBody(boxBody(Vec3(0.5, 0.5, 0.5), 1.0, Vec3(0.0, 0.0, 0.7)));
  const BodyId ball = ode.createBody(sphereBody(0.1, 0.2, Vec3(0.0, 0.0, 1.5)));
  for (int i = 0; i < 150; ++i) ode.step(0.01);
  const BodyState sf = ode.state(fixed);
  expectNear(sf.position, platform.position, 0.0, "platform position");
  EXPECT_EQ(sf.orientation.coeffs(), platform.orientation.coeffs());
  expectNear(sf.com, platform.position + platform.orientation * platform.comOffset, 1e-15,
             "platform com");
  EXPECT_NEAR(ode.state(box).com.z(), 0.4 + 0.25, 1e-3);
  EXPECT_NEAR(ode.state(ball).com.z(), 0.4 + 0.5 + 0.1, 2e-3);
  EXPECT_LT(ode.state(ball).linearVelocity.norm(), 1e-2);
}

// Steps a backend with a contact so that collision code runs too.
void dropBallOnGround(Backend& backend) {
  backend.setGround(GroundDesc{});
  const BodyId id = backend.createBody(sphereBody(0.1, 1.0, Vec3(0.0, 0.0, 0.3)));
  for (int i = 0; i < 30; ++i) backend.step(0.01);
  EXPECT_NEAR(backend.state(id).com.z(), 0.1, 2e-3);
}

// ODE is initialised once per process however many backends live, in any destruction order.
TEST(OdeBackend, SeveralBackendsLiveAndDieInAnyOrder) {
  for (bool firstDiesFirst : {true, false}) {
    auto first = std::make_unique<OdeBackend>();
    auto second = std::make_unique<OdeBackend>();
    dropBallOnGround(*first);
    if (firstDiesFirst) {
      first.reset();
      dropBallOnGround(*second);
      second.reset();
    } else {
      second.reset();
      // The first one still works after the other one is gone.
      const BodyId id = first->createBody(sphereBody(0.1, 1.0, Vec3(3.0, 0.0, 0.3)));
      for (int i = 0; i < 30; ++i) first->step(0.01);
      EXPECT_NEAR(first->state(id).com.z(), 0.1, 2e-3);
      first.reset();
    }
  }
  // After every backend is gone (ODE closed), a new one initialises ODE again.
  OdeBackend again;
  dropBallOnGround(again);
}

// Per-thread ODE data is set up on each thread that steps a backend.
TEST(OdeBackend, BackendsRunOnOtherThreads) {
  OdeBackend mainThread;
  std::thread worker([] {
    OdeBackend onWorker;
    dropBallOnGround(onWorker);
  });
  worker.join();
  dropBallOnGround(mainThread);
  // A backend created on one thread and stepped on another.
  auto moved = std::make_unique<OdeBackend>();
  std::thread stepper([&] { dropBallOnGround(*moved); });
  stepper.join();
}

TEST(OdeBackend, OffersHingeAndFixedJoints) {
  OdeBackend ode;
  EXPECT_TRUE(ode.capabilities().hingeJoints);
  EXPECT_TRUE(ode.capabilities().fixedJoints);
  const BodyId a = ode.createBody(sphereBody(0.1, 1.0, Vec3(0.0, 0.0, 1.0)));
  const BodyId b = ode.createBody(sphereBody(0.1, 1.0, Vec3(1.0, 0.0, 1.0)));
  EXPECT_EQ(ode.createHingeJoint(a, b, Vec3(0.5, 0.0, 1.0), Vec3::UnitY(), std::nullopt).index, 0u);
  EXPECT_EQ(ode.createBallJoint(a, BodyId{}, Vec3(0.0, 0.0, 2.0)).index, 1u);
  EXPECT_EQ(ode.createFixedJoint(b, BodyId{}).index, 2u);
  EXPECT_EQ(ode.jointCount(), 3u);
}

// A hinge stop has no restitution; its position correction (dParamStopERP = 0.05 of the
// overshoot per step, the overshoot being below one step's turn) sends a door thrown into it back
// at no more than 5 % of its impact speed. ODE's default stop ERP (the world's 0.2) would give up
// to 20 %.
TEST(OdeBackend, HingeStopReturnsAtMostFivePercentOfTheImpactSpeed) {
  for (const double spin : {3.0, -3.0}) {
    OdeBackend ode;
    ode.setGravity(Vec3::Zero());
    BodyDesc door = boxBody(Vec3(0.8, 0.04, 1.0), 1.0, Vec3(0.4, 0.0, 1.0));
    door.angularVelocity = Vec3(0.0, 0.0, spin);
    door.linearVelocity = door.angularVelocity.cross(Vec3(0.4, 0.0, 0.0));
    const BodyId id = ode.createBody(door);
    ode.createHingeJoint(id, BodyId{}, Vec3(0.0, 0.0, 1.0), Vec3::UnitZ(), HingeLimits{-0.5, 0.3});
    for (int i = 0; i < 300; ++i) ode.step(0.002);
    const double after = ode.state(id).angularVelocity.z();
    EXPECT_LT(after * spin, 0.0) << "spin " << spin << ": not sent back";
    EXPECT_LE(std::abs(after), 0.05 * std::abs(spin)) << "spin " << spin;
  }
}

// --- Native handles and game objects -----------------------------------------------------------

Vec3 odeVec(const dReal* v) { return Vec3(v[0], v[1], v[2]); }

// A game's own sphere (kg, m) in the backend's world, at `position`, its geom in `space` (the
// backend's by default).
dBodyID addGameSphere(OdeBackend& ode, double mass, double radius, const Vec3& position,
                      dSpaceID space = nullptr) {
  dBodyID body = dBodyCreate(ode.world());
  dMass m;
  dMassSetSphereTotal(&m, mass, radius);
  dBodySetMass(body, &m);
  dBodySetPosition(body, position.x(), position.y(), position.z());
  dGeomSetBody(dCreateSphere(space ? space : ode.space(), radius), body);
  return body;
}

TEST(OdeBackend, NativeHandlesAreTheLiveWorld) {
  OdeBackend ode;
  const BodyId ball = ode.createBody(sphereBody(0.1, 1.0, Vec3(0, 0, 10)));
  BodyDesc wall = boxBody(Vec3(1, 1, 1), 1.0, Vec3(50, 0, 0));
  wall.isStatic = true;
  const BodyId w = ode.createBody(wall);
  dBodyID b = ode.body(ball);
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(dBodyGetWorld(b), ode.world());
  expectNear(odeVec(dBodyGetPosition(b)), ode.state(ball).com, 0.0, "ODE body origin");
  EXPECT_EQ(dGeomGetBody(ode.geom(ball)), b);
  EXPECT_EQ(dGeomGetSpace(ode.geom(ball)), ode.space());
  EXPECT_EQ(ode.body(w), nullptr);  // a static body is a geom alone
  EXPECT_EQ(dGeomGetSpace(ode.geom(w)), ode.space());
  // A game body far from gale's falls like any ODE body, and gale's body moves exactly as in a
  // world without it.
  dBodyID game = addGameSphere(ode, 2.0, 0.2, Vec3(0, 20, 10));
  OdeBackend alone;
  const BodyId aloneBall = alone.createBody(sphereBody(0.1, 1.0, Vec3(0, 0, 10)));
  for (int i = 0; i < 100; ++i) {
    ode.step(0.01);
    alone.step(0.01);
  }
  EXPECT_NEAR(dBodyGetLinearVel(game)[2], -kG * 1.0, 1e-9);
  EXPECT_EQ(ode.state(ball).com, alone.state(aloneBall).com);
  EXPECT_EQ(ode.state(ball).linearVelocity, alone.state(aloneBall).linearVelocity);
  ode.removeBody(ball);
  EXPECT_THROW(ode.body(ball), std::invalid_argument);
  EXPECT_THROW(ode.geom(ball), std::invalid_argument);
  // The game body and its geom are left for the backend to destroy with its world and space.
}

TEST(OdeBackend, GameGeomsCollideWithGaleBodies) {
  // Gale balls (r = 0.1 m) dropped on a game slab in the backend's space and on one in a game
  // sub-space, and game balls, one in the backend's space and one in the game's sub-space,
  // dropped on static gale blocks: all four come to rest on top (slab and block tops at
  // z = 0.1 m, so ball centres at 0.2 m). The sub-space's ball is pushed only if the contact is
  // made with its own geom, not with the sub-space.
  OdeBackend ode;
  dGeomID slab = dCreateBox(ode.space(), 1.0, 1.0, 0.2);
  dGeomSetPosition(slab, 0, 0, 0);
  dSpaceID gameSpace = dSimpleSpaceCreate(ode.space());
  dGeomSetPosition(dCreateBox(gameSpace, 1.0, 1.0, 0.2), 3, 0, 0);
  const BodyId onSlab = ode.createBody(sphereBody(0.1, 1.0, Vec3(0, 0, 0.5)));
  const BodyId onSubSpace = ode.createBody(sphereBody(0.1, 1.0, Vec3(3, 0, 0.5)));
  BodyDesc block = boxBody(Vec3(1, 1, 0.2), 1.0, Vec3(6, 0, 0));
  block.isStatic = true;
  ode.createBody(block);
  block.position.x() = 9;
  ode.createBody(block);
  dBodyID game = addGameSphere(ode, 1.0, 0.1, Vec3(6, 0, 0.5));
  dBodyID gameInSubSpace = addGameSphere(ode, 1.0, 0.1, Vec3(9, 0, 0.5), gameSpace);
  for (int i = 0; i < 120; ++i) ode.step(1.0 / 120.0);
  EXPECT_NEAR(ode.state(onSlab).com.z(), 0.2, 2e-3);
  EXPECT_NEAR(ode.state(onSubSpace).com.z(), 0.2, 2e-3);
  for (dBodyID b : {game, gameInSubSpace}) {
    EXPECT_NEAR(dBodyGetPosition(b)[2], 0.2, 2e-3);
    EXPECT_LT(odeVec(dBodyGetLinearVel(b)).norm(), 0.05);
  }
  // This time the game destroys its own objects first (the sub-space takes its geoms along).
  dGeomDestroy(dBodyGetFirstGeom(game));
  dBodyDestroy(game);
  dSpaceDestroy(gameSpace);
  dBodyDestroy(gameInSubSpace);
  dGeomDestroy(slab);
  ode.step(0.01);
}

TEST(OdeBackend, RemovingAGaleBodyDetachesAGameJointOnIt) {
  // A game ball hangs by a game joint from a gale ball, which hangs from the world by a gale
  // joint. Removing the gale ball leaves the game joint attached to nothing: the game ball falls
  // freely (v = v0 - g t exactly) until the game destroys its joint.
  OdeBackend ode;
  const BodyId top = ode.createBody(sphereBody(0.1, 1.0, Vec3(0, 0, 5)));
  ode.createBallJoint(top, BodyId{}, Vec3(0, 0, 5.5));
  dBodyID game = addGameSphere(ode, 1.0, 0.1, Vec3(0, 0, 4));
  dJointID j = dJointCreateBall(ode.world(), nullptr);
  dJointAttach(j, game, ode.body(top));
  dJointSetBallAnchor(j, 0, 0, 4.5);
  for (int i = 0; i < 50; ++i) ode.step(0.01);
  EXPECT_NEAR(dBodyGetPosition(game)[2], 4.0, 1e-3);  // it hung there
  ode.removeBody(top);
  EXPECT_EQ(ode.liveJointCount(), 0u);
  EXPECT_EQ(dJointGetBody(j, 0), nullptr);
  EXPECT_EQ(dJointGetBody(j, 1), nullptr);
  const double v0 = dBodyGetLinearVel(game)[2];
  for (int i = 0; i < 50; ++i) ode.step(0.01);
  EXPECT_NEAR(dBodyGetLinearVel(game)[2], v0 - kG * 0.5, 1e-9);
  dJointDestroy(j);
}

}  // namespace
}  // namespace gale
