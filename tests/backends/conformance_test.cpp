// Backend conformance: every compiled backend must pass the same checks against analytic
// references. Parameterised on the registry's list, so a new backend is tested by being listed.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "cases.h"
#include "gale/core/simulation.h"
#include "gale/backends/registry.h"

namespace gale {
namespace {

constexpr double kG = 9.81;

class Conformance : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<Backend> make() { return createBackend(GetParam()); }
};

BodyDesc sphereDesc(double radius, double mass, const Vec3& position) {
  BodyDesc d;
  d.shape.type = ShapeType::Sphere;
  d.shape.radius = radius;
  d.mass = mass;
  d.inertia = shapeCentroidalInertia(d.shape, mass);
  d.position = position;
  return d;
}

BodyDesc boxDesc(const Vec3& size, double mass) {
  BodyDesc d;
  d.shape.type = ShapeType::Box;
  d.shape.size = size;
  d.mass = mass;
  d.inertia = shapeCentroidalInertia(d.shape, mass);
  return d;
}

// Expects `call` to throw std::invalid_argument whose message contains `message`.
template <class Call>
void rejects(Call&& call, const std::string& message) {
  try {
    call();
    ADD_FAILURE() << "accepted; expected '" << message << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
  }
}

TEST_P(Conformance, NameMatchesRegistry) { EXPECT_EQ(make()->name(), GetParam()); }

TEST_P(Conformance, GroundLiesAcrossItsUpDirection) {
  // A Y-up world: gravity along -y, the ground the plane y = 0.5 (up given at any length).
  auto backend = make();
  backend->setGravity(Vec3(0, -9.81, 0));
  rejects([&] { backend->setGround(GroundDesc{0.5, 0.5, 0.0, Vec3::Zero()}); }, "non-zero");
  rejects([&] { backend->setGround(GroundDesc{0.5, 0.5, 0.0, Vec3(0, std::nan(""), 0)}); },
          "not finite");
  backend->setGround(GroundDesc{0.5, 0.5, 0.0, Vec3(0, 3, 0)});
  const BodyId id = backend->createBody(sphereDesc(0.1, 1.0, Vec3(0.0, 1.5, 0.0)));
  for (int i = 0; i < 240; ++i) backend->step(1.0 / 60.0);
  const BodyState s = backend->state(id);
  EXPECT_NEAR(s.com.y(), 0.6, 1e-3);  // resting on it, the centre one radius above
  EXPECT_NEAR(s.com.x(), 0.0, 1e-9);
  EXPECT_NEAR(s.com.z(), 0.0, 1e-9);
}

TEST_P(Conformance, FreeFallMatchesGravity) {
  // v = g t exactly after n steps of any dt (both engines are semi-implicit Euler in velocity).
  auto backend = make();
  backend->setGravity(Vec3(0, 0, -kG));
  const BodyId id = backend->createBody(sphereDesc(0.1, 2.0, Vec3(0, 0, 100)));
  const double dt = 0.01;
  for (int i = 0; i < 100; ++i) backend->step(dt);
  const BodyState s = backend->state(id);
  EXPECT_NEAR(s.linearVelocity.z(), -kG * 1.0, 1e-9);
  // Position: within one step's O(g t dt) of the exact 100 - g t^2 / 2.
  EXPECT_NEAR(s.com.z(), 100.0 - 0.5 * kG, kG * 1.0 * dt);
}

TEST_P(Conformance, OffCentreForceGivesTorqueAndSpinUp) {
  // One step with F at r from the COM: dv = dt F / m, domega = dt I^-1 (r x F).
  auto backend = make();
  backend->setGravity(Vec3::Zero());
  const BodyDesc d = boxDesc(Vec3(1.0, 2.0, 0.5), 3.0);
  const BodyId id = backend->createBody(d);
  const Vec3 com = backend->state(id).com;
  const Vec3 r(0.5, 0.0, 0.25), f(0.0, 6.0, 0.0);
  const double dt = 0.01;
  backend->addForceAtPoint(id, f, com + r);
  backend->step(dt);
  const BodyState s = backend->state(id);
  EXPECT_LT((s.linearVelocity - dt * f / d.mass).norm(), 1e-12);
  const Vec3 expected = dt * d.inertia.inverse() * r.cross(f);
  EXPECT_LT((s.angularVelocity - expected).norm(), 1e-9 * expected.norm());
  // The force lasted one step only.
  backend->step(dt);
  EXPECT_LT((backend->state(id).linearVelocity - dt * f / d.mass).norm(), 1e-12);
}

TEST_P(Conformance, BodyWithComOffsetRotatesAboutItsCom) {
  // A box whose COM sits 0.4 m from its pivot along x, spinning at 2 rad/s about world z in zero
  // gravity: the COM stays put and the pivot circles it at radius 0.4 m.
  auto backend = make();
  backend->setGravity(Vec3::Zero());
  BodyDesc d = boxDesc(Vec3(0.2, 0.2, 0.2), 1.0);
  d.inertia = Vec3(0.1, 0.1, 0.1).asDiagonal();  // isotropic: no precession to reason about
  d.comOffset = Vec3(0.4, 0.0, 0.0);
  d.position = Vec3(1.0, 2.0, 3.0);
  d.angularVelocity = Vec3(0.0, 0.0, 2.0);
  const BodyId id = backend->createBody(d);
  const Vec3 com0 = backend->state(id).com;
  EXPECT_LT((com0 - Vec3(1.4, 2.0, 3.0)).norm(), 1e-12);
  const double dt = 1.0 / 240.0;
  const int n = 240;  // 1 s: the body turns 2 rad
  for (int i = 0; i < n; ++i) backend->step(dt);
  const BodyState s = backend->state(id);
  EXPECT_LT((s.com - com0).norm(), 1e-9);
  EXPECT_NEAR((s.position - s.com).norm(), 0.4, 1e-6);
  const Vec3 expected = com0 - 0.4 * Vec3(std::cos(2.0), std::sin(2.0), 0.0);
  EXPECT_LT((s.position - expected).norm(), 1e-4);
}

TEST_P(Conformance, StatesReadBackTheCreationPose) {
  auto backend = make();
  BodyDesc d = boxDesc(Vec3(0.3, 0.5, 0.7), 2.0);
  d.comOffset = Vec3(0.05, -0.1, 0.35);
  d.position = Vec3(1, -2, 3);
  d.orientation = Quat(Eigen::AngleAxisd(0.6, Vec3(1, 1, 0).normalized()));
  d.linearVelocity = Vec3(0.5, 0.25, -1);
  d.angularVelocity = Vec3(0.1, -0.2, 0.3);
  const BodyId id = backend->createBody(d);
  const BodyState s = backend->state(id);
  EXPECT_LT((s.position - d.position).norm(), 1e-12);
  EXPECT_LT(s.orientation.angularDistance(d.orientation), 1e-9);
  EXPECT_LT((s.com - (d.position + d.orientation * d.comOffset)).norm(), 1e-12);
  EXPECT_LT((s.linearVelocity - d.linearVelocity).norm(), 1e-12);
  EXPECT_LT((s.angularVelocity - d.angularVelocity).norm(), 1e-12);
  std::vector<BodyState> all(1);
  backend->readStates(all);
  EXPECT_LT((all[0].com - s.com).norm(), 1e-15);
}

TEST_P(Conformance, BallJointKeepsItsAnchor) {
  // Two boxes hanging from the world by ball joints, released sideways.
  auto backend = make();
  backend->setGravity(Vec3(0, 0, -kG));
  BodyDesc a = boxDesc(Vec3(0.1, 0.1, 1.0), 1.0);
  a.position = Vec3(0, 0, 2.0);
  a.orientation = Quat(Eigen::AngleAxisd(0.5, Vec3::UnitY()));
  const Vec3 top = a.position + a.orientation * Vec3(0, 0, 1.0);
  const BodyId ia = backend->createBody(a);
  BodyDesc b = boxDesc(Vec3(0.1, 0.1, 1.0), 0.5);
  b.position = a.position - a.orientation * Vec3(0, 0, 1.0);
  b.orientation = a.orientation;
  const BodyId ib = backend->createBody(b);
  backend->createBallJoint(ia, BodyId{}, top);
  backend->createBallJoint(ia, ib, a.position);
  // Anchors in each body's reference frame.
  const auto local = [&](BodyId id, const Vec3& world) {
    const BodyState s = backend->state(id);
    return Vec3(s.orientation.inverse() * (world - s.position));
  };
  const Vec3 topInA = local(ia, top), midInA = local(ia, a.position), midInB = local(ib, a.position);
  double worst = 0.0;
  // Joint drift of both engines grows with dt^2 (about 1 cm at 100 Hz for this chain); 2 ms
  // keeps it under the 1 mm asserted here.
  for (int i = 0; i < 1000; ++i) {
    backend->step(1.0 / 500.0);
    const BodyState sa = backend->state(ia), sb = backend->state(ib);
    worst = std::max(worst, (sa.position + sa.orientation * topInA - top).norm());
    worst = std::max(worst, ((sa.position + sa.orientation * midInA) -
                             (sb.position + sb.orientation * midInB)).norm());
  }
  EXPECT_LT(worst, 1e-3);
  // It did swing.
  EXPECT_GT(std::abs(backend->state(ia).angularVelocity.y()) + 
            std::abs(backend->state(ib).angularVelocity.y()), 0.1);
}

TEST_P(Conformance, SphereRestsOnTheGround) {
  auto backend = make();
  backend->setGravity(Vec3(0, 0, -kG));
  backend->setGround({0.25, 0.5, 0.0});
  const BodyId id = backend->createBody(sphereDesc(0.1, 1.0, Vec3(0, 0, 1.0)));
  for (int i = 0; i < 240; ++i) backend->step(1.0 / 120.0);
  const BodyState s = backend->state(id);
  EXPECT_NEAR(s.com.z(), 0.35, 0.01);  // ground height + radius, within contact softness
  EXPECT_LT(s.linearVelocity.norm(), 0.05);
}

TEST_P(Conformance, StaticBodyNeverMoves) {
  auto backend = make();
  backend->setGravity(Vec3(0, 0, -kG));
  BodyDesc wall = boxDesc(Vec3(1, 1, 1), 1.0);
  wall.isStatic = true;
  wall.position = Vec3(0, 0, 0);
  const BodyId w = backend->createBody(wall);
  const BodyId ball = backend->createBody(sphereDesc(0.1, 1.0, Vec3(0, 0, 1.5)));
  for (int i = 0; i < 240; ++i) backend->step(1.0 / 120.0);
  const BodyState s = backend->state(w);
  EXPECT_LT((s.position - wall.position).norm(), 1e-15);
  EXPECT_EQ(s.linearVelocity, Vec3::Zero());
  EXPECT_NEAR(backend->state(ball).com.z(), 0.6, 0.01);  // landed on the box top at z = 0.5
}

// Speed of a sphere with a fixed drag coefficient falling from rest in air, through Simulation.
Scene fallingSphere(double radius, double mass, std::optional<double> cd) {
  Scene scene;
  BodySpec b;
  b.name = "ball";
  b.shape.type = ShapeType::Sphere;
  b.shape.radius = radius;
  b.mass = mass;
  b.inertia = shapeCentroidalInertia(b.shape, mass);
  b.position = Vec3(0, 0, 1000);
  b.aero.kind = AeroKind::Sphere;
  b.aero.dragCoefficient = cd;
  scene.bodies.push_back(b);
  return scene;
}

TEST_P(Conformance, SphereFallFollowsTanhProfileAndTerminalSpeed) {
  // v(t) = v_t tanh(g t / v_t), v_t = sqrt(2 m g / (rho S C_D)).
  const double r = 0.1, m = 0.3, cd = 0.5;
  const double vt = std::sqrt(2.0 * m * kG / (1.225 * std::numbers::pi * r * r * cd));
  auto backend = make();
  Simulation sim(fallingSphere(r, m, cd), *backend);
  const double dt = 1.0 / 600.0;
  double worst = 0.0;
  for (int i = 0; i < 6000; ++i) {
    sim.step(dt);
    const double exact = vt * std::tanh(kG * sim.time() / vt);
    worst = std::max(worst, std::abs(-sim.states()[0].linearVelocity.z() - exact));
  }
  EXPECT_LT(worst, 2e-3 * vt);  // first-order time stepping error
  for (int i = 0; i < 6000; ++i) sim.step(dt);  // 20 s: tanh(g t / v_t) = 1 - 2e-10
  EXPECT_NEAR(-sim.states()[0].linearVelocity.z(), vt, 1e-6 * vt);
}

TEST_P(Conformance, SphereReachesRhodesLawTerminalSpeed) {
  // With C_D(Re) the terminal speed solves m g = rho V^2 S C_D(Re(V)) / 2; find it by bisection.
  const double r = 0.0335, m = 0.057;
  const Fluid air = Fluid::air();
  const auto residual = [&](double v) {
    const double re = air.reynolds(v, 2.0 * r);
    const double cd = 24.0 / re + 6.0 / (1.0 + std::sqrt(re)) + 0.4;
    return 0.5 * air.density * v * v * std::numbers::pi * r * r * cd - m * kG;
  };
  double lo = 1e-3, hi = 200.0;
  for (int i = 0; i < 200; ++i) (residual(0.5 * (lo + hi)) > 0 ? hi : lo) = 0.5 * (lo + hi);
  const double vt = 0.5 * (lo + hi);
  auto backend = make();
  Simulation sim(fallingSphere(r, m, std::nullopt), *backend);
  for (int i = 0; i < 60 * 30; ++i) sim.step(1.0 / 60.0);
  EXPECT_NEAR(-sim.states()[0].linearVelocity.z(), vt, 1e-6 * vt);
}

TEST_P(Conformance, LightSphereFiredFastLosesSpeedWithoutReversing) {
  // 0.5 g, 2 cm radius at 40 m/s, dt = 0.02 s, no gravity: speed drops, direction kept.
  Scene scene = fallingSphere(0.02, 0.5e-3, std::nullopt);
  scene.world.gravity = Vec3::Zero();
  scene.bodies[0].linearVelocity = Vec3(40, 0, 0);
  auto backend = make();
  Simulation sim(scene, *backend);
  double previous = 40.0;
  for (int i = 0; i < 50; ++i) {
    sim.step(0.02);
    const double vx = sim.states()[0].linearVelocity.x();
    EXPECT_GT(vx, 0.0) << i;
    EXPECT_LT(vx, previous) << i;
    previous = vx;
  }
}

TEST_P(Conformance, PaperSquareFallsStablyAtGameTimeStep) {
  // A 0.1 g, 5 cm paper square falling flat at dt = 1/60 s: bounded, and it settles at the plate's
  // broadside terminal speed sqrt(2 m g / (rho S C_N90)) with C_N90 = 1.128 for a square.
  Scene scene;
  BodySpec b;
  b.name = "paper";
  b.shape.type = ShapeType::Box;
  b.shape.size = Vec3(0.05, 0.05, 1e-4);
  b.shape.center = Vec3(0, 0, 0.5e-4);
  b.comOffset = b.shape.center;
  b.mass = 1e-4;
  b.inertia = shapeCentroidalInertia(b.shape, b.mass);
  b.position = Vec3(0, 0, 100);
  b.aero.kind = AeroKind::FlatPlate;
  scene.bodies.push_back(b);
  const double vt = std::sqrt(2.0 * 1e-4 * kG / (1.225 * 0.0025 * 1.128));
  auto backend = make();
  Simulation sim(scene, *backend);
  double fastest = 0.0;
  for (int i = 0; i < 600; ++i) {
    sim.step(1.0 / 60.0);
    fastest = std::max(fastest, sim.states()[0].linearVelocity.norm());
  }
  EXPECT_LT(fastest, 1.05 * vt);  // no overshoot beyond the terminal speed
  EXPECT_NEAR(-sim.states()[0].linearVelocity.z(), vt, 1e-3 * vt);
}

// --- Pendulum and free rotation (tests/validation/cases.cpp: the same numbers the report prints)

void expectChecks(const validation::Outcome& o, const std::string& backend) {
  ASSERT_FALSE(o.checks.empty());
  for (const validation::Check& c : o.checks)
    EXPECT_TRUE(c.passed()) << backend << ", " << c.quantity << ": expected " << c.expected
                            << ", got " << c.measured << " (error " << c.error()
                            << ", tolerance " << c.tolerance << ")";
}

TEST_P(Conformance, SmallPendulumOnABallJointKeepsItsPeriod) {
  // A body hung from the world by a ball joint, released at theta0 = 0.05 rad, swings for
  // 10.5 s at dt = 1 ms (about five periods): a 2 cm sphere 1 m below the pivot and a uniform
  // 1 m rod hung from one end. Reference: T = 2 pi sqrt(I_pivot / (m g d)) with the
  // finite-amplitude factor 1 + theta0^2 / 16 + 11 theta0^4 / 3072, I_pivot by the parallel-axis
  // theorem. Tolerance 2e-5 T: semi-implicit Euler's period shift (omega dt)^2 / 24 is 4e-7 at
  // this step, the rest is room for the joint's position correction.
  const validation::Outcome o = validation::findCase("pendulum").run(GetParam());
  ASSERT_EQ(o.checks.size(), 2u);
  expectChecks(o, GetParam());
}

TEST_P(Conformance, FreeAsymmetricBodyConservesAngularMomentum) {
  // No gravity, no aerodynamics: a 3 kg box with principal moments 0.03, 0.05, 0.07 kg m^2 on
  // turned axes (a full inertia tensor), an off-centre COM, spinning at (2, 4, 1) rad/s, not
  // about a principal axis, so it tumbles. L = R I R^T omega (world) and E = omega . L / 2 are
  // constants of the motion. Both engines step the rotation to first order with an implicit
  // gyroscopic term, which loses energy (never gains it): the drift halves when dt halves; at
  // dt = 0.5 ms over 10 s, |L - L0| < 1 % |L0| and E > 0.98 E0 (measured on both: 0.42 % and
  // 1.1 %); at dt = 1/60 s regression bounds of 15 % and 30 % (measured: ODE 4 % and 10 %,
  // Bullet 10 % and 25 %).
  const validation::Outcome o = validation::findCase("angular_momentum").run(GetParam());
  expectChecks(o, GetParam());
}

// --- Hinge and fixed joints, inertia, static bodies ------------------------------------------

// Rotation angle (rad, in (-pi, pi]) of q about the unit axis u: the twist of q's swing-twist
// decomposition, exact when q is a pure rotation about u.
double twistAbout(const Quat& q, const Vec3& u) {
  double angle = 2.0 * std::atan2(q.vec().dot(u), q.w());
  if (angle > std::numbers::pi) angle -= 2.0 * std::numbers::pi;
  if (angle <= -std::numbers::pi) angle += 2.0 * std::numbers::pi;
  return angle;
}

// The hinge angle Backend::createHingeJoint defines, computed from the two bodies' states: with
// Da, Db the rotations of a and b since creation (world), Db = Da * R(axis, angle), R a rotation
// about the world axis at creation. `b` null: the world (no rotation).
struct HingeAngle {
  Quat qa0, qb0 = Quat::Identity();
  Vec3 axis;
  double operator()(const Quat& qa, const Quat& qb = Quat::Identity()) const {
    const Quat da = qa * qa0.conjugate();
    const Quat db = qb * qb0.conjugate();
    return twistAbout(da.conjugate() * db, axis);
  }
};

// Adds the couple (pure torque, N m) `torque` to a body: two opposite forces about its COM.
void addTorque(Backend& backend, BodyId id, const Vec3& torque) {
  const Vec3 com = backend.state(id).com;
  const Vec3 n = torque.normalized();
  const Vec3 r = 0.5 * n.unitOrthogonal();  // m
  const Vec3 f = n.cross(r) / r.squaredNorm() * (0.5 * torque.norm());  // 2 r x f = torque
  backend.addForces(std::vector<AppliedForce>{{id, f, com + r}, {id, -f, com - r}});
}

// A point fixed in a body, given in the world at creation and followed through the body's states.
struct Attached {
  Vec3 local;
  Attached(const BodyState& s, const Vec3& world)
      : local(s.orientation.conjugate() * (world - s.position)) {}
  Vec3 at(const BodyState& s) const { return s.position + s.orientation * local; }
};

BodyDesc boxAt(const Vec3& size, double mass, const Vec3& position, const Quat& orientation) {
  BodyDesc d = boxDesc(size, mass);
  d.position = position;
  d.orientation = orientation;
  return d;
}

TEST_P(Conformance, HingeKeepsItsAxis) {
  // A swinging door on a moving frame: the frame (a post) hangs from the world by a ball joint at
  // its top; the door (b) is hinged to it along the post's edge, a line tilted 0.4 rad from the
  // vertical, and is thrown open at 4 rad/s. Gravity loads the hinge across its axis and swings
  // the pair. Over 2 s at dt = 2 ms the two bodies' copies of the axis stay parallel and of the
  // anchor together, both to 1e-3, while the door turns by radians relative to the post.
  auto backend = make();
  backend->setGravity(Vec3(0, 0, -kG));
  const Quat tilt(Eigen::AngleAxisd(0.4, Vec3::UnitX()));
  const Vec3 axis = tilt * Vec3::UnitZ();
  BodyDesc post = boxAt(Vec3(0.2, 0.2, 1.2), 10.0, Vec3(0, 0, 2.0), tilt);
  post.shape.center = Vec3(0, 0, 0.6);  // pivot at the bottom of the post
  post.comOffset = post.shape.center;
  const Vec3 top = post.position + tilt * Vec3(0, 0, 1.2);
  const Vec3 anchor = post.position + tilt * Vec3(0.1, 0, 0.6);  // on the post's edge
  BodyDesc door = boxAt(Vec3(0.8, 0.04, 1.0), 1.0, Vec3::Zero(), tilt);
  door.position = anchor + tilt * Vec3(0.4, 0, 0);  // door centre, 0.4 m out from the hinge line
  door.angularVelocity = 4.0 * axis;
  door.linearVelocity = door.angularVelocity.cross(door.position - anchor);
  const BodyId ip = backend->createBody(post);
  const BodyId id = backend->createBody(door);
  backend->createBallJoint(ip, BodyId{}, top);
  backend->createHingeJoint(ip, id, anchor, 2.5 * axis, std::nullopt);  // any length

  const BodyState p0 = backend->state(ip), d0 = backend->state(id);
  const Vec3 axisInPost = p0.orientation.conjugate() * axis;
  const Vec3 axisInDoor = d0.orientation.conjugate() * axis;
  const Attached anchorOnPost(p0, anchor), anchorOnDoor(d0, anchor);
  const HingeAngle angle{p0.orientation, d0.orientation, axis};
  double worstAxis = 0.0, worstAnchor = 0.0, turned = 0.0, previous = 0.0, postSwing = 0.0;
  for (int i = 0; i < 1000; ++i) {
    backend->step(0.002);
    const BodyState p = backend->state(ip), d = backend->state(id);
    const Vec3 ap = p.orientation * axisInPost, ad = d.orientation * axisInDoor;
    worstAxis = std::max(worstAxis, std::atan2(ap.cross(ad).norm(), ap.dot(ad)));
    worstAnchor = std::max(worstAnchor, (anchorOnPost.at(p) - anchorOnDoor.at(d)).norm());
    const double now = angle(p.orientation, d.orientation);
    turned += std::abs(std::remainder(now - previous, 2.0 * std::numbers::pi));
    previous = now;
    postSwing = std::max(postSwing, p.orientation.angularDistance(p0.orientation));
  }
  EXPECT_LT(worstAxis, 1e-3);
  EXPECT_LT(worstAnchor, 1e-3);
  EXPECT_GT(turned, 3.0);     // the door swung a long way about the hinge
  EXPECT_GT(postSwing, 0.1);  // and the frame moved too
}

TEST_P(Conformance, HingeLimitsStopTheRotation) {
  // A stop acts once it has been passed, so a door turning at omega overshoots it by less than one
  // step's turn, omega dt. The stop is inelastic except for its position correction, which sends
  // the door back at no more than a few per cent of its impact speed (the adapters document 5 %).
  const double lower = -0.5, upper = 0.3, dt = 0.002;
  // 1. Thrown at 3 rad/s about a vertical axis (gravity loads the hinge but exerts no torque
  //    about it), one run per stop.
  for (const double spin : {3.0, -3.0}) {
    auto backend = make();
    backend->setGravity(Vec3(0, 0, -kG));
    const Vec3 axis = Vec3::UnitZ();
    BodyDesc door = boxAt(Vec3(0.8, 0.04, 1.0), 1.0, Vec3(0.4, 0, 1.0), Quat::Identity());
    const Vec3 anchor(0, 0, 1.0);
    door.angularVelocity = spin * axis;
    door.linearVelocity = door.angularVelocity.cross(door.position - anchor);
    const BodyId id = backend->createBody(door);
    backend->createHingeJoint(id, BodyId{}, anchor, axis, HingeLimits{lower, upper});
    const HingeAngle angle{backend->state(id).orientation, Quat::Identity(), axis};
    // Hinged to the world, the angle is minus the door's own turn: spinning +z drives it down.
    double lowest = 0.0, highest = 0.0;
    for (int i = 0; i < 400; ++i) {
      backend->step(dt);
      const double a = angle(backend->state(id).orientation);
      lowest = std::min(lowest, a);
      highest = std::max(highest, a);
    }
    const double overshoot = spin > 0 ? lower - lowest : highest - upper;
    EXPECT_GT(overshoot, 0.0) << "spin " << spin << ": never reached the stop";
    EXPECT_LT(overshoot, std::abs(spin) * dt) << "spin " << spin;
    // Sent back slowly, and never beyond the starting angle (0).
    EXPECT_LT(std::abs(backend->state(id).angularVelocity.z()), 0.1 * std::abs(spin))
        << "spin " << spin;
    EXPECT_LT(spin > 0 ? highest : -lowest, 1e-9) << "spin " << spin;
  }
  // 2. A trapdoor: a horizontal door on a horizontal hinge falls under gravity onto its stop and
  //    comes to rest on it. Its centre is along +y of the hinge line (+x), so it turns about -x:
  //    the angle (minus the door's turn, b being the world) rises to the upper stop.
  auto backend = make();
  backend->setGravity(Vec3(0, 0, -kG));
  const BodyId id = backend->createBody(
      boxAt(Vec3(0.8, 0.8, 0.04), 2.0, Vec3(0, 0.4, 1.0), Quat::Identity()));
  backend->createHingeJoint(id, BodyId{}, Vec3(0, 0, 1.0), Vec3::UnitX(),
                            HingeLimits{lower, upper});
  const HingeAngle angle{backend->state(id).orientation, Quat::Identity(), Vec3::UnitX()};
  const Attached hingePoint(backend->state(id), Vec3(0, 0, 1.0));
  double highest = 0.0, worstAnchor = 0.0;
  for (int i = 0; i < 400; ++i) {
    backend->step(dt);
    const BodyState s = backend->state(id);
    highest = std::max(highest, angle(s.orientation));
    worstAnchor = std::max(worstAnchor, (hingePoint.at(s) - Vec3(0, 0, 1.0)).norm());
  }
  // Impact speed from energy: m g r sin(upper) = I omega^2 / 2 about the hinge line, with
  // r = 0.4 m and I = m (0.8^2 + 0.04^2) / 12 + m r^2.
  const double inertia = 2.0 * (0.64 + 0.0016) / 12.0 + 2.0 * 0.16;
  const double impact = std::sqrt(2.0 * 2.0 * kG * 0.4 * std::sin(upper) / inertia);
  EXPECT_GT(highest, upper);
  EXPECT_LT(highest - upper, impact * dt);
  EXPECT_LT(worstAnchor, 1e-3);      // the stop does not pull the hinge apart
  // At rest on the stop (to a limit cycle of 1e-4 rad: gravity turns the door by
  // 17 rad/s^2 dt^2 = 7e-5 rad per step between the stop's corrections).
  EXPECT_NEAR(angle(backend->state(id).orientation), upper, 1e-4);
  EXPECT_LT(backend->state(id).angularVelocity.norm(), 1e-2);
}

TEST_P(Conformance, HingeAngleSignConvention) {
  // The hinge angle is b's rotation relative to a, right-handed about the axis; a null or static
  // b is the world. Asymmetric stops {-0.2, 0.6} tell the two directions apart: a torque turning
  // the angle up must end at 0.6, down at -0.2, whichever bodies the engine sees first.
  const double lower = -0.2, upper = 0.6;
  const Vec3 axis = Vec3(1, -2, 3).normalized();
  const Quat frame(Eigen::AngleAxisd(0.7, Vec3(0.3, 1, 0.2).normalized()));
  enum class Case { DoorToWorld, DoorToStatic, StaticToDoor, TwoDoors };
  for (const Case c : {Case::DoorToWorld, Case::DoorToStatic, Case::StaticToDoor, Case::TwoDoors}) {
    for (const double direction : {1.0, -1.0}) {
      auto backend = make();
      backend->setGravity(Vec3::Zero());
      const Vec3 anchor(0.5, -0.5, 2.0);
      // A door whose plane contains the axis, its centre 0.4 m from the hinge line.
      const Vec3 out = axis.unitOrthogonal();
      const Quat doorOrientation = Quat::FromTwoVectors(frame * Vec3::UnitZ(), axis) * frame;
      BodyDesc door = boxAt(Vec3(0.3, 0.3, 0.3), 1.0, anchor + 0.4 * out, doorOrientation);
      // A full inertia tensor and an off-centre COM: the engines' joint frames live in the
      // principal COM frame (Bullet) or the COM frame (ODE), not the reference frame.
      const Mat3 turn =
          Eigen::AngleAxisd(0.5, Vec3(0.3, -1.0, 0.4).normalized()).toRotationMatrix();
      door.inertia = turn * Vec3(0.01, 0.02, 0.03).asDiagonal() * turn.transpose();
      door.comOffset = Vec3(0.05, -0.04, 0.03);
      BodyDesc other = boxAt(Vec3(0.3, 0.3, 0.3), 2.0, anchor - 0.4 * out, frame);
      other.isStatic = (c == Case::DoorToStatic || c == Case::StaticToDoor);
      const BodyId d = backend->createBody(door);
      const BodyId o = backend->createBody(other);
      const std::optional<HingeLimits> limits = HingeLimits{lower, upper};
      // Torques (N m) that drive the gale angle up when direction = +1.
      Vec3 onDoor = Vec3::Zero(), onOther = Vec3::Zero();
      switch (c) {
        case Case::DoorToWorld:  // a = door, b = world: the angle is minus the door's turn
          backend->createHingeJoint(d, BodyId{}, anchor, axis, limits);
          onDoor = -direction * axis;
          break;
        case Case::DoorToStatic:  // a = door, b = static body: the same as the world
          backend->createHingeJoint(d, o, anchor, axis, limits);
          onDoor = -direction * axis;
          break;
        case Case::StaticToDoor:  // a = static body, b = door: the angle is the door's turn
          backend->createHingeJoint(o, d, anchor, axis, limits);
          onDoor = direction * axis;
          break;
        case Case::TwoDoors:  // a = other, b = door, both free: opposite torques
          backend->createHingeJoint(o, d, anchor, axis, limits);
          onDoor = direction * axis;
          onOther = -direction * axis;
          break;
      }
      const BodyState d0 = backend->state(d), o0 = backend->state(o);
      const bool doorIsA = (c == Case::DoorToWorld || c == Case::DoorToStatic);
      const HingeAngle angle = doorIsA ? HingeAngle{d0.orientation, o0.orientation, axis}
                                       : HingeAngle{o0.orientation, d0.orientation, axis};
      for (int i = 0; i < 500; ++i) {
        addTorque(*backend, d, 0.5 * onDoor);
        if (c == Case::TwoDoors) addTorque(*backend, o, 0.5 * onOther);
        backend->step(0.002);
      }
      const BodyState ds = backend->state(d), os = backend->state(o);
      const double now = doorIsA ? angle(ds.orientation, os.orientation)
                                 : angle(os.orientation, ds.orientation);
      // Free, 0.5 N m would turn the door by ~1.5 rad in 1 s: it is held at the stop.
      EXPECT_NEAR(now, direction > 0 ? upper : lower, 1e-3)
          << "case " << static_cast<int>(c) << ", direction " << direction;
      // Cross-check through the world rotation of the door alone where the other side is fixed.
      if (c != Case::TwoDoors) {
        const double doorTurn = twistAbout(ds.orientation * d0.orientation.conjugate(), axis);
        EXPECT_NEAR(doorTurn, doorIsA ? -now : now, 1e-3);
      }
    }
  }
}

TEST_P(Conformance, FixedJointKeepsTheRelativePose) {
  // A tumbling pair in gravity: a box hangs from the world by a ball joint at one corner, and a
  // second, lighter box is welded to it off to one side; both start spinning about a skew axis.
  // Over 2 s at dt = 2 ms the second box's pose in the first's frame stays within 1e-3 m and
  // 1e-3 rad of where it started, while the pair turns through large angles.
  auto backend = make();
  backend->setGravity(Vec3(0, 0, -kG));
  const Quat q0(Eigen::AngleAxisd(0.5, Vec3(1, 2, 0).normalized()));
  BodyDesc a = boxAt(Vec3(0.6, 0.2, 0.1), 2.0, Vec3(0, 0, 3.0), q0);
  BodyDesc b = boxAt(Vec3(0.2, 0.2, 0.4), 0.7, a.position + q0 * Vec3(0.3, 0.25, 0.1),
                         q0 * Quat(Eigen::AngleAxisd(0.3, Vec3::UnitZ())));
  b.comOffset = Vec3(0.0, 0.05, 0.05);
  const Vec3 corner = a.position + q0 * Vec3(-0.3, -0.1, 0.05);
  const Vec3 spin(1.0, -2.0, 3.0);  // rad/s, world; both bodies move as one rigid body
  a.angularVelocity = b.angularVelocity = spin;
  a.linearVelocity = spin.cross(a.position + q0 * a.comOffset - corner);
  b.linearVelocity = spin.cross(b.position + b.orientation * b.comOffset - corner);
  const BodyId ia = backend->createBody(a);
  const BodyId ib = backend->createBody(b);
  backend->createBallJoint(ia, BodyId{}, corner);
  backend->createFixedJoint(ia, ib);
  const BodyState a0 = backend->state(ia), b0 = backend->state(ib);
  const Quat rel0 = a0.orientation.conjugate() * b0.orientation;
  const Vec3 pos0 = a0.orientation.conjugate() * (b0.position - a0.position);
  double worstPos = 0.0, worstRot = 0.0, tumbled = 0.0;
  for (int i = 0; i < 1000; ++i) {
    backend->step(0.002);
    const BodyState sa = backend->state(ia), sb = backend->state(ib);
    const Quat rel = sa.orientation.conjugate() * sb.orientation;
    const Vec3 pos = sa.orientation.conjugate() * (sb.position - sa.position);
    worstPos = std::max(worstPos, (pos - pos0).norm());
    worstRot = std::max(worstRot, rel.angularDistance(rel0));
    tumbled = std::max(tumbled, sa.orientation.angularDistance(a0.orientation));
  }
  EXPECT_LT(worstPos, 1e-3);
  EXPECT_LT(worstRot, 1e-3);
  EXPECT_GT(tumbled, 1.5);
}

TEST_P(Conformance, FixedJointToTheWorldHoldsABodyStill) {
  // A box with an off-centre COM, welded to the world (b null) or to a static body: under gravity
  // it stays where it was created (free, it would fall 4.9 m in the same 1 s).
  for (const bool toStatic : {false, true}) {
    auto backend = make();
    backend->setGravity(Vec3(0, 0, -kG));
    BodyDesc d = boxAt(Vec3(0.5, 0.3, 0.2), 3.0, Vec3(1, 2, 3),
                           Quat(Eigen::AngleAxisd(0.8, Vec3(1, -1, 2).normalized())));
    d.comOffset = Vec3(0.2, 0.1, -0.05);
    const BodyId id = backend->createBody(d);
    BodyId other{};
    if (toStatic) {
      BodyDesc wall = boxAt(Vec3(1, 1, 1), 1.0, Vec3(5, 0, 0), Quat::Identity());
      wall.isStatic = true;
      other = backend->createBody(wall);
    }
    backend->createFixedJoint(id, other);
    double worstPos = 0.0, worstRot = 0.0;
    for (int i = 0; i < 500; ++i) {
      backend->step(0.002);
      const BodyState s = backend->state(id);
      worstPos = std::max(worstPos, (s.position - d.position).norm());
      worstRot = std::max(worstRot, s.orientation.angularDistance(d.orientation));
    }
    EXPECT_LT(worstPos, 1e-6) << "to static: " << toStatic;
    EXPECT_LT(worstRot, 1e-6) << "to static: " << toStatic;
    EXPECT_LT(backend->state(id).linearVelocity.norm(), 1e-6) << "to static: " << toStatic;
  }
}

TEST_P(Conformance, CylinderInertiaMatchesTheAnalyticTensor) {
  // A solid cylinder (r = 0.1 m, L = 0.6 m, m = 2 kg) created with shapeCentroidalInertia, its
  // body turned arbitrarily, the cylinder along the body's z and, in a second run, along its y.
  // From rest, one step of a pure torque tau about the cylinder's own axis gives
  // domega = dt tau / I_zz with I_zz = m r^2 / 2, and about either transverse axis
  // domega = dt tau / I_xx with I_xx = I_yy = m (3 r^2 + L^2) / 12, along the torque.
  const double r = 0.1, length = 0.6, m = 2.0, tau = 0.3, dt = 0.01;
  const double izz = m * r * r / 2.0, ixx = m * (3.0 * r * r + length * length) / 12.0;
  const Quat body(Eigen::AngleAxisd(1.1, Vec3(0.2, -0.7, 1.0).normalized()));
  const std::array<std::pair<Vec3, double>, 3> cases{
      {{Vec3::UnitX(), ixx}, {Vec3::UnitY(), ixx}, {Vec3::UnitZ(), izz}}};
  for (const Quat& shapeTurn :
       {Quat::Identity(), Quat(Eigen::AngleAxisd(-0.5 * std::numbers::pi, Vec3::UnitX()))}) {
    Shape shape;
    shape.type = ShapeType::Cylinder;
    shape.radius = r;
    shape.length = length;
    shape.orientation = shapeTurn;
    const Quat cylinder = body * shape.orientation;  // the cylinder's axes in the world
    for (const auto& [localAxis, moment] : cases) {
      auto backend = make();
      backend->setGravity(Vec3::Zero());
      BodyDesc d;
      d.shape = shape;
      d.mass = m;
      d.inertia = shapeCentroidalInertia(shape, m);
      d.position = Vec3(0, 1, 2);
      d.orientation = body;
      const BodyId id = backend->createBody(d);
      const Vec3 worldAxis = cylinder * localAxis;
      addTorque(*backend, id, tau * worldAxis);
      backend->step(dt);
      const Vec3 expected = dt * tau / moment * worldAxis;
      const BodyState s = backend->state(id);
      EXPECT_LT((s.angularVelocity - expected).norm(), 1e-9 * expected.norm())
          << "cylinder axis " << localAxis.transpose() << ": got " << s.angularVelocity.transpose()
          << ", want " << expected.transpose();
      EXPECT_LT(s.linearVelocity.norm(), 1e-12);
    }
  }
}

TEST_P(Conformance, StaticBodyNeverMovesWhenHitAndPushed) {
  // A static block, turned and with an off-centre COM, is hit by a 10 kg ball at 10 m/s, pushed
  // by 1 kN at a corner every step, and pulled by a heavy door hinged to it: its state stays the
  // creation state exactly, and the ball is stopped by it.
  auto backend = make();
  backend->setGravity(Vec3(0, 0, -kG));
  BodyDesc block = boxAt(Vec3(1, 1, 1), 5.0, Vec3(0, 0, 1),
                             Quat(Eigen::AngleAxisd(0.3, Vec3::UnitZ())));
  block.comOffset = Vec3(0.1, 0.2, 0.3);
  block.isStatic = true;
  const BodyId ib = backend->createBody(block);
  BodyDesc ball = sphereDesc(0.2, 10.0, Vec3(-2, 0, 1.0));
  ball.linearVelocity = Vec3(10, 0, 0);
  const BodyId iball = backend->createBody(ball);
  // A horizontal 20 kg door whose centre is 0.5 m out from its hinge line (along x, at y = 1.2).
  BodyDesc door = boxAt(Vec3(0.8, 0.8, 0.05), 20.0, Vec3(0, 1.7, 1.0), Quat::Identity());
  const BodyId id = backend->createBody(door);
  backend->createHingeJoint(ib, id, Vec3(0.0, 1.2, 1.0), Vec3::UnitX(), std::nullopt);
  const BodyState s0 = backend->state(ib);
  double lowestDoor = door.position.z();  // m
  for (int i = 0; i < 240; ++i) {
    backend->addForceAtPoint(ib, Vec3(1000, -500, 200), Vec3(0.5, 0.5, 1.5));
    backend->step(1.0 / 240.0);
    lowestDoor = std::min(lowestDoor, backend->state(id).com.z());
    const BodyState s = backend->state(ib);
    ASSERT_EQ(s.position, s0.position) << "step " << i;
    ASSERT_EQ(s.orientation.coeffs(), s0.orientation.coeffs()) << "step " << i;
    ASSERT_EQ(s.com, s0.com) << "step " << i;
    ASSERT_EQ(s.linearVelocity, Vec3::Zero()) << "step " << i;
    ASSERT_EQ(s.angularVelocity, Vec3::Zero()) << "step " << i;
  }
  EXPECT_LT((s0.position - block.position).norm(), 1e-12);
  // The ball hit the block (it lost its speed along x) and the door swung down on its hinge
  // (through the block: jointed bodies do not collide).
  EXPECT_LT(backend->state(iball).linearVelocity.x(), 1.0);
  EXPECT_LT(backend->state(iball).com.x(), -0.6);
  EXPECT_LT(lowestDoor, 0.6);
}

TEST_P(Conformance, BodiesJointedToAStaticBodyDoNotCollideWithIt) {
  // Jointed bodies do not collide (docs/scene-format.md), also when one side is static. Three
  // 0.2 m balls, apart from each other, hang at rest 0.5 m below their pivots, each overlapping
  // a static post by 5 cm.
  // The first hangs from the post by a ball joint, the second by a hinge (axis y): without
  // contacts between them they stay where they hang; with them the overlap would shove them out
  // and they would swing. The third hangs from the world, not the post, and is pushed out and
  // swings: contacts with the post are otherwise still there.
  auto backend = make();
  backend->setGravity(Vec3(0, 0, -kG));
  BodyDesc post = boxAt(Vec3(0.2, 0.2, 2.5), 1.0, Vec3(0, 0, 1.25), Quat::Identity());
  post.isStatic = true;
  const BodyId ipost = backend->createBody(post);
  const Vec3 drop(0, 0, 0.5);  // pivot above the ball's centre (m)
  const Vec3 ballAt(0.25, 0.0, 1.5), hingedAt(-0.25, 0.0, 1.5), looseAt(0.0, 0.25, 0.9);
  const BodyId ball = backend->createBody(sphereDesc(0.2, 1.0, ballAt));
  backend->createBallJoint(ball, ipost, ballAt + drop);
  const BodyId hinged = backend->createBody(sphereDesc(0.2, 1.0, hingedAt));
  backend->createHingeJoint(ipost, hinged, hingedAt + drop, Vec3::UnitY(), std::nullopt);
  const BodyId loose = backend->createBody(sphereDesc(0.2, 1.0, looseAt));
  backend->createBallJoint(loose, BodyId{}, looseAt + drop);
  for (int i = 0; i < 60; ++i) backend->step(1.0 / 60.0);
  EXPECT_LT((backend->state(ball).com - ballAt).norm(), 2e-3);
  EXPECT_LT(backend->state(ball).linearVelocity.norm(), 0.02);
  EXPECT_LT((backend->state(hinged).com - hingedAt).norm(), 2e-3);
  EXPECT_LT(backend->state(hinged).linearVelocity.norm(), 0.02);
  // The unjointed pair still collides: the loose ball was pushed away from the post.
  EXPECT_GT(backend->state(loose).com.y(), looseAt.y() + 0.02);
}

TEST_P(Conformance, HingeAndFixedJointArgumentsAreValidated) {
  auto backend = make();
  EXPECT_TRUE(backend->capabilities().hingeJoints);
  EXPECT_TRUE(backend->capabilities().fixedJoints);
  const BodyId a = backend->createBody(sphereDesc(0.1, 1.0, Vec3(0, 0, 1)));
  const BodyId b = backend->createBody(sphereDesc(0.1, 1.0, Vec3(1, 0, 1)));
  BodyDesc wall = boxDesc(Vec3(1, 1, 1), 1.0);
  wall.isStatic = true;
  const BodyId s1 = backend->createBody(wall);
  wall.position = Vec3(3, 0, 0);
  const BodyId s2 = backend->createBody(wall);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const double pi = std::numbers::pi;
  const Vec3 p(0.5, 0, 1), z = Vec3::UnitZ();
  rejects([&] { backend->createHingeJoint(a, a, p, z, std::nullopt); }, "two different bodies");
  rejects([&] { backend->createHingeJoint(s1, s2, p, z, std::nullopt); }, "one dynamic body");
  rejects([&] { backend->createHingeJoint(s1, BodyId{}, p, z, std::nullopt); }, "one dynamic");
  rejects([&] { backend->createHingeJoint(a, BodyId{9}, p, z, std::nullopt); }, "no body with id");
  rejects([&] { backend->createHingeJoint(a, b, Vec3(nan, 0, 0), z, std::nullopt); },
          "hinge anchor is not finite");
  rejects([&] { backend->createHingeJoint(a, b, p, Vec3(0, inf, 0), std::nullopt); },
          "hinge axis is not finite");
  rejects([&] { backend->createHingeJoint(a, b, p, Vec3::Zero(), std::nullopt); }, "non-zero");
  rejects([&] { backend->createHingeJoint(a, b, p, z, HingeLimits{0.5, 0.4}); }, "<= upper");
  rejects([&] { backend->createHingeJoint(a, b, p, z, HingeLimits{-4.0, 0.0}); }, "[-pi, pi]");
  rejects([&] { backend->createHingeJoint(a, b, p, z, HingeLimits{0.0, 3.2}); }, "[-pi, pi]");
  rejects([&] { backend->createHingeJoint(a, b, p, z, HingeLimits{nan, 0.0}); }, "finite");
  rejects([&] { backend->createFixedJoint(b, b); }, "two different bodies");
  rejects([&] { backend->createFixedJoint(s2, s1); }, "one dynamic body");
  rejects([&] { backend->createFixedJoint(a, BodyId{7}); }, "no body with id 7");
  EXPECT_EQ(backend->jointCount(), 0u);
  // Accepted: the full range, a locked hinge, a tiny or long axis, any order of static and
  // dynamic; ids count all joint kinds together.
  EXPECT_EQ(backend->createBallJoint(a, b, p).index, 0u);
  EXPECT_EQ(backend->createHingeJoint(a, s1, p, Vec3(0, 1e-200, 0), HingeLimits{-pi, pi}).index,
            1u);
  EXPECT_EQ(backend->createHingeJoint(s2, b, p, Vec3(1e200, 1e200, 0), HingeLimits{0.2, 0.2})
                .index,
            2u);
  EXPECT_EQ(backend->createFixedJoint(s1, a).index, 3u);
  EXPECT_EQ(backend->createFixedJoint(b, BodyId{}).index, 4u);
  EXPECT_EQ(backend->jointCount(), 5u);
  backend->step(0.01);
  for (const BodyId id : {a, b}) EXPECT_TRUE(backend->state(id).com.allFinite());
}

// --- Bodies and joints at run time -------------------------------------------------------------

// A box tumbling about a skew axis, its COM off its pivot, moving at 1 m/s sideways and 3 m/s up.
BodyDesc tumbler(const Vec3& position, const Vec3& spin) {
  BodyDesc d = boxAt(Vec3(0.3, 0.5, 0.7), 2.0, position,
                     Quat(Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized())));
  d.comOffset = Vec3(0.05, -0.1, 0.2);
  d.linearVelocity = Vec3(1.0, 0.0, 3.0);
  d.angularVelocity = spin;
  return d;
}

// A force (N) 0.22 m off the body's COM: it pushes and turns.
void pushOffCentre(Backend& backend, BodyId id) {
  backend.addForceAtPoint(id, Vec3(0.5, -1.0, 2.0), backend.state(id).com + Vec3(0.1, 0.2, 0.0));
}

// The largest difference between two states: m, m/s, rad/s and rad alike.
double stateDifference(const BodyState& a, const BodyState& b) {
  return std::max({(a.position - b.position).norm(), (a.com - b.com).norm(),
                   (a.linearVelocity - b.linearVelocity).norm(),
                   (a.angularVelocity - b.angularVelocity).norm(),
                   a.orientation.angularDistance(b.orientation)});
}

// `s` is `s0` after n free steps of dt (s) under gravity (0, 0, -kG): the COM velocity exactly
// (1e-9 m/s), the COM position within the first-order error of the stepped parabola, g t dt (m).
void expectBallistic(const BodyState& s0, const BodyState& s, int n, double dt) {
  const double t = n * dt;
  const Vec3 g(0, 0, -kG);
  EXPECT_LT((s.linearVelocity - (s0.linearVelocity + g * t)).norm(), 1e-9);
  EXPECT_LT((s.com - (s0.com + s0.linearVelocity * t + 0.5 * g * t * t)).norm(), kG * t * dt);
}

bool isDefaultState(const BodyState& s) {
  return s.position == Vec3::Zero() && s.com == Vec3::Zero() &&
         s.orientation.coeffs() == Quat::Identity().coeffs() &&
         s.linearVelocity == Vec3::Zero() && s.angularVelocity == Vec3::Zero();
}

TEST_P(Conformance, RemovedBodyLeavesTheOthersAsIfItWereNeverThere) {
  // Three tumbling boxes 10 m apart, each pushed off its COM every step; the middle one is
  // removed after 50 of 200 steps. The other two end where they end in a run in which it never
  // existed, to round-off, and its slot reads back as a default state.
  const auto run = [&](bool withMiddle) {
    auto backend = make();
    backend->setGravity(Vec3(0, 0, -kG));
    const BodyId first = backend->createBody(tumbler(Vec3(0, 0, 50), Vec3(1, 2, -3)));
    BodyId middle;
    if (withMiddle) middle = backend->createBody(tumbler(Vec3(10, 0, 50), Vec3(-2, 1, 0)));
    const BodyId last = backend->createBody(tumbler(Vec3(20, 0, 50), Vec3(3, -1, 2)));
    for (int i = 0; i < 200; ++i) {
      if (withMiddle && i == 50) backend->removeBody(middle);
      if (withMiddle && i < 50) pushOffCentre(*backend, middle);
      pushOffCentre(*backend, first);
      pushOffCentre(*backend, last);
      backend->step(1.0 / 120.0);
    }
    if (withMiddle) {
      EXPECT_EQ(backend->bodyCount(), 3u);
      EXPECT_EQ(backend->liveBodyCount(), 2u);
      std::vector<BodyState> all(backend->bodyCount());
      backend->readStates(all);
      EXPECT_TRUE(isDefaultState(all[middle.index]));
      EXPECT_EQ(stateDifference(all[last.index], backend->state(last)), 0.0);
    }
    return std::pair{backend->state(first), backend->state(last)};
  };
  const auto [first, last] = run(true);
  const auto [firstAlone, lastAlone] = run(false);
  EXPECT_LT(stateDifference(first, firstAlone), 1e-12);
  EXPECT_LT(stateDifference(last, lastAlone), 1e-12);
  EXPECT_GT((last.com - Vec3(20, 0, 50)).norm(), 1.0);  // they did move
}

TEST_P(Conformance, RemovingAStaticBodyDropsWhatRestedOnIt) {
  // A ball resting on a static block falls freely once the block is removed:
  // v = v0 - g t exactly, z within one step's g t dt of z0 + v0 t - g t^2 / 2.
  auto backend = make();
  backend->setGravity(Vec3(0, 0, -kG));
  BodyDesc block = boxAt(Vec3(1, 1, 1), 1.0, Vec3::Zero(), Quat::Identity());
  block.isStatic = true;
  const BodyId ib = backend->createBody(block);
  const BodyId ball = backend->createBody(sphereDesc(0.1, 1.0, Vec3(0, 0, 0.6)));
  const double dt = 1.0 / 120.0;
  for (int i = 0; i < 120; ++i) backend->step(dt);
  EXPECT_NEAR(backend->state(ball).com.z(), 0.6, 0.01);  // resting on the block's top
  backend->removeBody(ib);
  rejects([&] { backend->state(ib); }, "body 0 was removed");
  const BodyState s0 = backend->state(ball);
  const int n = 60;
  for (int i = 0; i < n; ++i) backend->step(dt);
  const double t = n * dt;
  const BodyState s = backend->state(ball);
  EXPECT_NEAR(s.linearVelocity.z(), s0.linearVelocity.z() - kG * t, 1e-9);
  EXPECT_NEAR(s.com.z(), s0.com.z() + s0.linearVelocity.z() * t - 0.5 * kG * t * t, kG * t * dt);
}

TEST_P(Conformance, RemovedSlotsAreReusedWithANewGeneration) {
  auto backend = make();
  backend->setGravity(Vec3::Zero());
  const BodyId a = backend->createBody(sphereDesc(0.1, 1.0, Vec3(0, 0, 0)));
  const BodyId b = backend->createBody(sphereDesc(0.1, 1.0, Vec3(2, 0, 0)));
  const BodyId c = backend->createBody(sphereDesc(0.1, 1.0, Vec3(4, 0, 0)));
  EXPECT_EQ(b, BodyId{1});  // the first body of slot 1: generation 0
  backend->removeBody(b);
  EXPECT_EQ(backend->bodyCount(), 3u);
  EXPECT_EQ(backend->liveBodyCount(), 2u);
  EXPECT_FALSE(backend->isLive(b));
  EXPECT_TRUE(backend->isLive(a));
  EXPECT_FALSE(backend->bodyId(1).valid());
  EXPECT_EQ(backend->bodyId(2), c);
  rejects([&] { backend->state(b); }, "body 1 was removed");
  backend->removeBody(a);
  // The most recently freed slot first (0), then slot 1, then a new slot.
  const BodyId d = backend->createBody(sphereDesc(0.1, 1.0, Vec3(0, 6, 0)));
  const BodyId e = backend->createBody(sphereDesc(0.2, 1.0, Vec3(0, 8, 0)));
  const BodyId f = backend->createBody(sphereDesc(0.1, 1.0, Vec3(0, 10, 0)));
  EXPECT_EQ(d, (BodyId{0, 1}));
  EXPECT_EQ(e, (BodyId{1, 1}));
  EXPECT_EQ(f, (BodyId{3, 0}));
  EXPECT_NE(d, a);
  EXPECT_FALSE(backend->isLive(a));
  EXPECT_TRUE(backend->isLive(d));
  EXPECT_EQ(backend->bodyId(0), d);
  EXPECT_EQ(backend->liveBodyCount(), 4u);
  rejects([&] { backend->state(a); }, "stale id");
  // The slot holds the new body, not a trace of the old one.
  EXPECT_LT((backend->state(d).com - Vec3(0, 6, 0)).norm(), 1e-12);
  EXPECT_LT((backend->state(e).com - Vec3(0, 8, 0)).norm(), 1e-12);

  // A removed slot reads back as a default state, whatever the array held before.
  backend->removeBody(c);
  const BodyState junk{Vec3(1, 2, 3), Quat(0, 1, 0, 0), Vec3(4, 5, 6), Vec3(7, 8, 9),
                       Vec3(1, 1, 1)};
  std::vector<BodyState> all(backend->bodyCount(), junk);
  backend->readStates(all);
  EXPECT_TRUE(isDefaultState(all[2]));
  EXPECT_EQ(stateDifference(all[0], backend->state(d)), 0.0);
  EXPECT_EQ(stateDifference(all[1], backend->state(e)), 0.0);
  EXPECT_EQ(stateDifference(all[3], backend->state(f)), 0.0);

  // Joint slots are reused the same way.
  const JointId j = backend->createBallJoint(d, e, Vec3(0, 7, 0));
  EXPECT_EQ(j, JointId{0});
  backend->removeJoint(j);
  EXPECT_FALSE(backend->isLive(j));
  EXPECT_EQ(backend->jointCount(), 1u);
  EXPECT_EQ(backend->liveJointCount(), 0u);
  EXPECT_FALSE(backend->jointId(0).valid());
  const JointId k = backend->createBallJoint(e, f, Vec3(0, 9, 0));
  EXPECT_EQ(k, (JointId{0, 1}));
  EXPECT_TRUE(backend->isLive(k));
  EXPECT_EQ(backend->jointId(0), k);
  rejects([&] { backend->removeJoint(j); }, "stale id");
  backend->step(0.01);
  for (const BodyId id : {d, e, f}) EXPECT_TRUE(backend->state(id).com.allFinite());
}

TEST_P(Conformance, RemovingABodyRemovesItsJoints) {
  // 1. A pendulum bob removed: its joint goes with it.
  {
    auto backend = make();
    backend->setGravity(Vec3(0, 0, -kG));
    const BodyId bob = backend->createBody(sphereDesc(0.05, 1.0, Vec3(0.5, 0, 1.0)));
    const JointId rod = backend->createBallJoint(bob, BodyId{}, Vec3(0, 0, 2.0));
    for (int i = 0; i < 50; ++i) backend->step(0.01);
    backend->removeBody(bob);
    EXPECT_FALSE(backend->isLive(rod));
    EXPECT_EQ(backend->liveJointCount(), 0u);
    EXPECT_FALSE(backend->jointId(0).valid());
    rejects([&] { backend->removeJoint(rod); }, "joint 0 was removed");
    backend->step(0.01);
  }
  // 2. A four-link chain hung from the world, released 0.6 rad from the vertical, loses its
  //    second link while swinging. The first link still hangs from its pivot; the last two are
  //    one free piece: their joint holds, and their total momentum changes by gravity alone,
  //    (m2 + m3) g t, as nothing outside the pair acts on it.
  auto backend = make();
  backend->setGravity(Vec3(0, 0, -kG));
  const Quat tilt(Eigen::AngleAxisd(0.6, Vec3::UnitY()));
  const Vec3 down = tilt * Vec3(0, 0, -1.0), top(0, 0, 3.0);
  std::array<BodyId, 4> link;
  std::array<double, 4> mass{1.0, 1.5, 2.0, 2.5};
  for (std::size_t k = 0; k < 4; ++k)
    link[k] = backend->createBody(
        boxAt(Vec3(0.1, 0.1, 0.5), mass[k], top + (0.25 + 0.5 * k) * down, tilt));
  const JointId hang = backend->createBallJoint(link[0], BodyId{}, top);
  std::array<JointId, 3> joint;
  for (std::size_t k = 0; k < 3; ++k)
    joint[k] = backend->createBallJoint(link[k], link[k + 1], top + 0.5 * (k + 1) * down);
  const Attached topOf0(backend->state(link[0]), top);
  const Vec3 knee = top + 1.5 * down;  // the joint of links 2 and 3
  const Attached kneeOf2(backend->state(link[2]), knee), kneeOf3(backend->state(link[3]), knee);
  const double dt = 1.0 / 500.0;
  for (int i = 0; i < 100; ++i) backend->step(dt);
  backend->removeBody(link[1]);
  EXPECT_TRUE(backend->isLive(hang));
  EXPECT_FALSE(backend->isLive(joint[0]));
  EXPECT_FALSE(backend->isLive(joint[1]));
  EXPECT_TRUE(backend->isLive(joint[2]));
  EXPECT_EQ(backend->liveJointCount(), 2u);
  const auto momentum = [&] {
    return Vec3(mass[2] * backend->state(link[2]).linearVelocity +
                mass[3] * backend->state(link[3]).linearVelocity);
  };
  const Vec3 p0 = momentum();
  EXPECT_GT(p0.norm(), 1.0);  // the piece was swinging
  double worstKnee = 0.0, worstTop = 0.0;
  const int n = 250;
  for (int i = 0; i < n; ++i) {
    backend->step(dt);
    worstKnee = std::max(worstKnee, (kneeOf2.at(backend->state(link[2])) -
                                     kneeOf3.at(backend->state(link[3]))).norm());
    worstTop = std::max(worstTop, (topOf0.at(backend->state(link[0])) - top).norm());
  }
  const Vec3 expected = p0 + (mass[2] + mass[3]) * (n * dt) * Vec3(0, 0, -kG);
  EXPECT_LT((momentum() - expected).norm(), 1e-9 * expected.norm());
  EXPECT_LT(worstKnee, 1e-3);
  EXPECT_LT(worstTop, 1e-3);
}

TEST_P(Conformance, RemovedJointReleasesAHangingBodyIntoFreeFall) {
  // A ball swinging on a ball joint is let go: from the state at release, v = v0 - g t exactly,
  // the COM within one step's g t dt of com0 + v0 t - g t^2 / 2 (semi-implicit Euler), and the
  // spin of the (isotropic) ball is kept.
  auto backend = make();
  backend->setGravity(Vec3(0, 0, -kG));
  const BodyId ball = backend->createBody(sphereDesc(0.05, 1.0, Vec3(0.6, 0.2, 1.2)));
  const JointId j = backend->createBallJoint(ball, BodyId{}, Vec3(0, 0, 2.0));
  const double dt = 1.0 / 500.0;
  for (int i = 0; i < 200; ++i) backend->step(dt);
  backend->removeJoint(j);
  EXPECT_FALSE(backend->isLive(j));
  EXPECT_EQ(backend->liveJointCount(), 0u);
  const BodyState s0 = backend->state(ball);
  EXPECT_GT(s0.linearVelocity.norm(), 0.5);  // released while swinging
  const int n = 250;
  for (int i = 0; i < n; ++i) backend->step(dt);
  const BodyState s = backend->state(ball);
  expectBallistic(s0, s, n, dt);
  EXPECT_LT((s.angularVelocity - s0.angularVelocity).norm(), 1e-12);
}

TEST_P(Conformance, SetBodyStateTeleportsAndMotionGoesOnFromThere) {
  // A box with an off-centre COM and a full inertia tensor (principal axes turned away from its
  // reference axes), tumbling, is set to a new pose and velocities. It reads back exactly what
  // was set (the quaternion normalised, the COM from the pose); then its COM follows the
  // parabola from the new state and it spins steadily about the world axis it was set to spin
  // about, a principal axis (of the largest moment) of its inertia in the new orientation.
  auto backend = make();
  backend->setGravity(Vec3(0, 0, -kG));
  const Mat3 axes = Eigen::AngleAxisd(0.5, Vec3(0.3, -1.0, 0.4).normalized()).toRotationMatrix();
  BodyDesc d = boxAt(Vec3(0.3, 0.4, 0.5), 3.0, Vec3(1, 2, 3),
                     Quat(Eigen::AngleAxisd(0.3, Vec3::UnitX())));
  d.inertia = axes * Vec3(0.03, 0.05, 0.09).asDiagonal() * axes.transpose();
  d.comOffset = Vec3(0.1, -0.2, 0.15);
  d.angularVelocity = Vec3(1.0, -2.0, 0.5);
  const BodyId id = backend->createBody(d);
  for (int i = 0; i < 10; ++i) backend->step(0.01);

  const Quat q(Eigen::AngleAxisd(2.0, Vec3(-1, 0.5, 2).normalized()));
  const Vec3 spinAxis = q * (axes * Vec3::UnitZ());
  BodyState target;
  target.position = Vec3(-4, 5, 20);
  target.orientation = Quat(q.coeffs() * (1.0 + 4e-7));  // within 1e-6 of unit length
  target.com = Vec3(1e3, 1e3, 1e3);                       // ignored
  target.linearVelocity = Vec3(3, -2, 8);
  target.angularVelocity = 5.0 * spinAxis;
  backend->setBodyState(id, target);

  const BodyState s0 = backend->state(id);
  EXPECT_LT((s0.position - target.position).norm(), 1e-12);
  EXPECT_LT(s0.orientation.angularDistance(q), 1e-12);
  EXPECT_NEAR(s0.orientation.norm(), 1.0, 1e-15);
  EXPECT_LT((s0.com - (target.position + q * d.comOffset)).norm(), 1e-12);
  EXPECT_LT((s0.linearVelocity - target.linearVelocity).norm(), 1e-12);
  EXPECT_LT((s0.angularVelocity - target.angularVelocity).norm(), 1e-12);
  std::vector<BodyState> all(1);
  backend->readStates(all);
  EXPECT_EQ(stateDifference(all[0], s0), 0.0);

  const double dt = 1.0 / 120.0;
  const int n = 120;
  for (int i = 0; i < n; ++i) backend->step(dt);
  const double t = n * dt;
  const BodyState s = backend->state(id);
  expectBallistic(s0, s, n, dt);
  EXPECT_LT((s.angularVelocity - target.angularVelocity).norm(), 1e-9);
  const Quat turned = Quat(Eigen::AngleAxisd(5.0 * t, spinAxis)) * q;
  EXPECT_LT(s.orientation.angularDistance(turned), 1e-9);
}

TEST_P(Conformance, SetBodyStateKeepsTheForcesOfTheStep) {
  // A force added before the teleport still acts in the step after it, with the torque it had
  // about the COM where it was added: dv = dt F / m, domega = dt I^-1 (r x F).
  auto backend = make();
  backend->setGravity(Vec3::Zero());
  const BodyDesc d = boxDesc(Vec3(1.0, 2.0, 0.5), 3.0);
  const BodyId id = backend->createBody(d);
  const Vec3 r(0.5, 0.0, 0.25), f(0.0, 6.0, 0.0);
  backend->addForceAtPoint(id, f, backend->state(id).com + r);
  BodyState target = backend->state(id);
  target.position = Vec3(10, -5, 2);
  backend->setBodyState(id, target);
  const double dt = 0.01;
  backend->step(dt);
  const BodyState s = backend->state(id);
  EXPECT_LT((s.linearVelocity - dt * f / d.mass).norm(), 1e-12);
  const Vec3 expected = dt * d.inertia.inverse() * r.cross(f);
  EXPECT_LT((s.angularVelocity - expected).norm(), 1e-9 * expected.norm());
  EXPECT_LT((s.com - target.position).norm(), 1e-3);
}

TEST_P(Conformance, SetBodyStateTurnsTheInertiaWithTheBody) {
  // A body with a full inertia tensor I (reference axes) set to a new orientation R, at rest:
  // one step of a pure torque tau gives domega = dt (R I R^T)^-1 tau, the inertia of the new
  // pose, not of the old one.
  auto backend = make();
  backend->setGravity(Vec3::Zero());
  const Mat3 axes = Eigen::AngleAxisd(0.5, Vec3(0.3, -1.0, 0.4).normalized()).toRotationMatrix();
  BodyDesc d = boxDesc(Vec3(0.3, 0.4, 0.5), 3.0);
  d.inertia = axes * Vec3(0.03, 0.05, 0.09).asDiagonal() * axes.transpose();
  d.comOffset = Vec3(0.1, -0.2, 0.15);
  const BodyId id = backend->createBody(d);
  BodyState target;
  target.position = Vec3(1, 2, 3);
  target.orientation = Quat(Eigen::AngleAxisd(1.3, Vec3(2, -1, 0.5).normalized()));
  backend->setBodyState(id, target);
  const Vec3 tau(0.2, -0.1, 0.3);  // N m
  addTorque(*backend, id, tau);
  const double dt = 0.01;
  backend->step(dt);
  const Mat3 r = target.orientation.toRotationMatrix();
  const Vec3 expected = dt * (r * d.inertia * r.transpose()).inverse() * tau;
  EXPECT_LT((backend->state(id).angularVelocity - expected).norm(), 1e-9 * expected.norm());
}

TEST_P(Conformance, SetBodyStateRejectsBadStates) {
  auto backend = make();
  BodyDesc wall = boxDesc(Vec3(1, 1, 1), 1.0);
  wall.isStatic = true;
  const BodyId s = backend->createBody(wall);
  const BodyId id = backend->createBody(sphereDesc(0.1, 1.0, Vec3(0, 0, 3)));
  const BodyState before = backend->state(id);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  // Sets `before` with one change.
  const auto setWith = [&](auto&& change) {
    BodyState changed = before;
    change(changed);
    backend->setBodyState(id, changed);
  };
  rejects([&] { backend->setBodyState(s, before); }, "body 0 is static");
  rejects([&] { setWith([](BodyState& x) { x.orientation.w() = 1.01; }); }, "unit quaternion");
  rejects([&] { setWith([&](BodyState& x) { x.position.y() = nan; }); }, "position is not finite");
  rejects([&] { setWith([&](BodyState& x) { x.linearVelocity.x() = inf; }); },
          "linear velocity is not finite");
  rejects([&] { setWith([&](BodyState& x) { x.angularVelocity.z() = nan; }); },
          "angular velocity is not finite");
  EXPECT_EQ(stateDifference(backend->state(id), before), 0.0);
}

TEST_P(Conformance, JointedPairsStillSkipCollisionsAfterRemovalAndReuse) {
  // The geometry of BodiesJointedToAStaticBodyDoNotCollideWithIt: a 0.2 m ball hangs at rest
  // 0.5 m below its pivot, overlapping a static post by 5 cm. Jointed to the post it stays where
  // it hangs; hung from the world instead, the post pushes it out. The adapters' records of
  // which pairs are linked must follow removals and slot reuse (where the engine may also
  // reuse the memory of a destroyed body or geom).
  auto backend = make();
  backend->setGravity(Vec3(0, 0, -kG));
  BodyDesc post = boxAt(Vec3(0.2, 0.2, 2.5), 1.0, Vec3(0, 0, 1.25), Quat::Identity());
  post.isStatic = true;
  BodyId ipost = backend->createBody(post);
  const Vec3 ballAt(0.25, 0.0, 1.5), pivot = ballAt + Vec3(0, 0, 0.5);
  const auto hangs = [&](BodyId ball) {
    for (int i = 0; i < 30; ++i) backend->step(1.0 / 60.0);
    return (backend->state(ball).com - ballAt).norm() < 2e-3;
  };
  const auto pushedOut = [&](BodyId ball) {
    for (int i = 0; i < 60; ++i) backend->step(1.0 / 60.0);
    return backend->state(ball).com.x() > ballAt.x() + 0.02;
  };
  // Two joints link the ball to the post; with one of them removed the pair is still linked.
  const BodyId a = backend->createBody(sphereDesc(0.2, 1.0, ballAt));
  const JointId ball = backend->createBallJoint(a, ipost, pivot);
  backend->createHingeJoint(ipost, a, pivot, Vec3::UnitY(), std::nullopt);
  EXPECT_TRUE(hangs(a));
  backend->removeJoint(ball);
  EXPECT_TRUE(hangs(a)) << "one of two joints removed";
  // Removing the ball removes its hinge; a new ball in its slot, hung from the world, collides.
  backend->removeBody(a);
  const BodyId b = backend->createBody(sphereDesc(0.2, 1.0, ballAt));
  EXPECT_EQ(b, (BodyId{a.index, a.generation + 1}));
  backend->createBallJoint(b, BodyId{}, pivot);
  EXPECT_TRUE(pushedOut(b)) << "a ball in a reused slot, not jointed to the post";
  // And the next one in that slot, jointed to the post, does not.
  backend->removeBody(b);
  const BodyId c = backend->createBody(sphereDesc(0.2, 1.0, ballAt));
  backend->createBallJoint(ipost, c, pivot);
  EXPECT_TRUE(hangs(c)) << "a ball in a reused slot, jointed to the post";
  // Both the post and the ball replaced: the new pair is not linked.
  backend->removeBody(ipost);
  EXPECT_EQ(backend->liveJointCount(), 0u);
  backend->removeBody(c);
  const BodyId d = backend->createBody(sphereDesc(0.2, 1.0, ballAt));  // c's slot
  ipost = backend->createBody(post);                                   // the post's slot
  EXPECT_EQ(d, (BodyId{c.index, 3}));
  EXPECT_EQ(ipost, (BodyId{0, 1}));
  backend->createBallJoint(d, BodyId{}, pivot);
  EXPECT_TRUE(pushedOut(d)) << "a new post and a new ball in reused slots";

  // Two dynamic balls overlapping by 5 cm, linked by two joints, in zero gravity: they stay put
  // until the last joint between them is removed, then they push each other apart.
  auto free = make();
  free->setGravity(Vec3::Zero());
  const BodyId left = free->createBody(sphereDesc(0.2, 1.0, Vec3(0, 0, 1)));
  const BodyId right = free->createBody(sphereDesc(0.2, 1.0, Vec3(0.35, 0, 1)));
  const JointId j1 = free->createBallJoint(left, right, Vec3(0.175, 0, 1));
  const JointId j2 = free->createBallJoint(right, left, Vec3(0.175, 0, 1));
  const auto gap = [&] {
    for (int i = 0; i < 30; ++i) free->step(1.0 / 60.0);
    return (free->state(right).com - free->state(left).com).norm();
  };
  EXPECT_NEAR(gap(), 0.35, 1e-3);
  free->removeJoint(j1);
  EXPECT_NEAR(gap(), 0.35, 1e-3) << "one of two joints removed";
  free->removeJoint(j2);
  EXPECT_GT(gap(), 0.37) << "no joint left";
}

TEST_P(Conformance, StaleAndUnknownIdsAreRejected) {
  auto backend = make();
  backend->setGravity(Vec3::Zero());
  const BodyId a = backend->createBody(sphereDesc(0.1, 1.0, Vec3(0, 0, 0)));
  const BodyId b = backend->createBody(sphereDesc(0.1, 1.0, Vec3(1, 0, 0)));
  const BodyId c = backend->createBody(sphereDesc(0.1, 1.0, Vec3(2, 0, 0)));
  backend->removeBody(c);
  const Vec3 f(1, 0, 0), p(2, 0, 0);
  rejects([&] { backend->addForceAtPoint(c, f, p); }, "body 2 was removed");
  // One bad id in a batch rejects the whole batch: `a` gets no force either.
  rejects([&] { backend->addForces(std::vector<AppliedForce>{{a, f, p}, {c, f, p}}); },
          "body 2 was removed");
  backend->step(0.01);
  EXPECT_EQ(backend->state(a).linearVelocity, Vec3::Zero());
  rejects([&] { backend->state(c); }, "body 2 was removed");
  rejects([&] { backend->setBodyState(c, BodyState{}); }, "body 2 was removed");
  rejects([&] { backend->removeBody(c); }, "body 2 was removed");
  rejects([&] { backend->createBallJoint(a, c, p); }, "body 2 was removed");
  rejects([&] { backend->createHingeJoint(c, a, p, Vec3::UnitZ(), std::nullopt); },
          "body 2 was removed");
  rejects([&] { backend->createFixedJoint(c, BodyId{}); }, "body 2 was removed");
  // Ids never handed out: an index past the slots, a generation the slot has not reached.
  rejects([&] { backend->state(BodyId{5}); }, "no body with id 5");
  rejects([&] { backend->state(BodyId{c.index, c.generation + 1}); }, "stale id");
  rejects([&] { backend->state(BodyId{a.index, 1}); }, "stale id");
  rejects([&] { backend->bodyId(3); }, "no body slot 3");
  EXPECT_FALSE(backend->isLive(BodyId{}));
  EXPECT_FALSE(backend->isLive(BodyId{7}));
  // The slot reused: the old id is stale, the new one works.
  const BodyId d = backend->createBody(sphereDesc(0.1, 1.0, Vec3(3, 0, 0)));
  EXPECT_EQ(d.index, c.index);
  rejects([&] { backend->addForceAtPoint(c, f, p); }, "stale id");
  rejects([&] { backend->state(c); }, "stale id");
  backend->addForceAtPoint(d, f, backend->state(d).com);
  // Joints.
  const JointId j = backend->createBallJoint(a, b, Vec3(0.5, 0, 0));
  backend->removeJoint(j);
  rejects([&] { backend->removeJoint(j); }, "joint 0 was removed");
  rejects([&] { backend->removeJoint(JointId{7}); }, "no joint with id 7");
  rejects([&] { backend->jointId(1); }, "no joint slot 1");
  EXPECT_FALSE(backend->isLive(JointId{}));
  EXPECT_FALSE(backend->isLive(j));
  backend->step(0.01);
  EXPECT_NEAR(backend->state(d).linearVelocity.x(), 0.01, 1e-12);  // the force on d acted
}

INSTANTIATE_TEST_SUITE_P(Backends, Conformance, ::testing::ValuesIn(availableBackends()),
                         [](const auto& param) { return param.param; });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(Conformance);

TEST(Registry, UnknownBackendNamesTheAvailableOnes) {
  try {
    createBackend("physx");
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("unknown backend 'physx'"), std::string::npos);
    for (const std::string& name : availableBackends())
      EXPECT_NE(what.find(name), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace gale
