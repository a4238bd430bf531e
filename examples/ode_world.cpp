// A game's own ODE world with gale's aerodynamics added through gale::OdeAero: a thrown ball
// with backspin (Magnus lift) and a playing card that flutters as it falls, stepped with
// dWorldStep at 60 Hz for 2 s. Writes the trajectory as CSV (the columns of `gale run --csv`) to
// standard output.
//
//   ode_world > ode_world.csv
//   gale run scenes/ball_and_card.scene --backend ode --dt 0.016666666666666666 --duration 2

#include <ode/ode.h>

#include <cstdio>
#include <exception>

#include "ball_and_card.h"
#include "gale/ode/ode_aero.h"
#include "trajectory_csv.h"

namespace {

using gale::Quat;
using gale::Vec3;

constexpr double kDt = 1.0 / 60.0;  // s

// A body whose origin is its centre of mass (ODE requires it), placed, moving and spinning.
dBodyID createBody(dWorldID world, const dMass& mass, const Vec3& com, const Quat& orientation,
                   const Vec3& velocity, const Vec3& spin) {
  dBodyID body = dBodyCreate(world);
  dBodySetMass(body, &mass);
  dBodySetPosition(body, com.x(), com.y(), com.z());
  const dQuaternion q{orientation.w(), orientation.x(), orientation.y(), orientation.z()};
  dBodySetQuaternion(body, q);
  dBodySetLinearVel(body, velocity.x(), velocity.y(), velocity.z());
  dBodySetAngularVel(body, spin.x(), spin.y(), spin.z());
  // Spinning bodies turn by the exact angle |w| dt each step, not ODE's first-order update.
  dBodySetFiniteRotationMode(body, 1);
  return body;
}

Vec3 vec(const dReal* v) { return Vec3(v[0], v[1], v[2]); }

void writeBody(double t, const char* name, dBodyID body) {
  const dReal* q = dBodyGetQuaternion(body);
  examples::writeTrajectoryRow(stdout, t, name, vec(dBodyGetPosition(body)),
                               Quat(q[0], q[1], q[2], q[3]), vec(dBodyGetLinearVel(body)),
                               vec(dBodyGetAngularVel(body)));
}

int run() {
  using examples::Ball;
  using examples::Card;
  dWorldID world = dWorldCreate();
  const Vec3& g = examples::kGravity;
  dWorldSetGravity(world, g.x(), g.y(), g.z());

  dMass mass;
  dMassSetSphereTotal(&mass, Ball::kMass, Ball::kRadius);
  dBodyID ball = createBody(world, mass, Ball::kCentre, Quat::Identity(), Ball::kVelocity,
                            Ball::kSpin);
  dMassSetBoxTotal(&mass, Card::kMass, Card::kSize.x(), Card::kSize.y(), Card::kSize.z());
  dBodyID card =
      createBody(world, mass, Card::centre(), Card::kOrientation, Vec3::Zero(), Card::kSpin);

  // gale's part: the aerodynamics of both bodies, in the ODE body frame (origin at the COM).
  gale::OdeAero aero(world);
  aero.setWind(examples::wind());
  const gale::AeroBodyId ballAero = aero.attach(ball, Ball::aero());
  const gale::AeroBodyId cardAero = aero.attach(card, Card::aero());

  examples::writeTrajectoryHeader(stdout);
  writeBody(aero.time(), Ball::kName, ball);
  writeBody(aero.time(), Card::kName, card);
  const int steps = static_cast<int>(examples::kDuration / kDt + 0.5);
  for (int step = 1; step <= steps; ++step) {
    aero.apply(kDt);             // forces for this step, from the states now
    dWorldStep(world, kDt);      // the game's step; ODE clears the forces after it
    writeBody(aero.time(), Ball::kName, ball);
    writeBody(aero.time(), Card::kName, card);
  }

  // Detach before the bodies go (dWorldDestroy destroys them).
  aero.detach(ballAero);
  aero.detach(cardAero);
  dWorldDestroy(world);
  return std::fflush(stdout) == 0 ? 0 : 1;
}

}  // namespace

int main() {
  dInitODE2(0);
  int status = 1;
  try {
    status = run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ode_world: %s\n", e.what());
  }
  dCloseODE();
  return status;
}
