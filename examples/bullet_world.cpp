// A game's own Bullet world (double precision) with gale's aerodynamics added through
// gale::BulletAero: a thrown ball with backspin (Magnus lift) and a playing card that flutters as
// it falls. The game steps it the usual way, stepSimulation(1/60, 10, 1/240): four internal
// substeps per frame, and BulletAero computes the forces anew in every one. Writes the trajectory
// at each frame as CSV (the columns of `gale run --csv`) to standard output.
//
//   bullet_world > bullet_world.csv
//   gale run scenes/ball_and_card.scene --backend bullet --dt 0.0041666666666666666 --duration 2

#include <btBulletDynamicsCommon.h>

#include <cstdint>
#include <cstdio>
#include <exception>
#include <memory>
#include <vector>

#include "ball_and_card.h"
#include "gale/bullet/bullet_aero.h"
#include "trajectory_csv.h"

namespace {

using gale::Quat;
using gale::Vec3;

constexpr double kFrame = 1.0 / 60.0;     // s, one stepSimulation call
constexpr double kSubstep = 1.0 / 240.0;  // s, Bullet's fixed internal step
constexpr int kMaxSubsteps = 10;

btVector3 bt(const Vec3& v) { return btVector3(v.x(), v.y(), v.z()); }
Vec3 vec(const btVector3& v) { return Vec3(v.x(), v.y(), v.z()); }

// The game's world and its bodies. Bullet's world owns nothing: bodies leave it before anything
// is destroyed, the world goes before its helpers.
class Game {
 public:
  Game() { world_.setGravity(bt(examples::kGravity)); }
  ~Game() {
    for (const auto& body : bodies_) world_.removeRigidBody(body.get());
  }
  Game(const Game&) = delete;
  Game& operator=(const Game&) = delete;

  btDiscreteDynamicsWorld& world() { return world_; }

  btRigidBody& addBody(std::unique_ptr<btCollisionShape> shape, double mass, const Vec3& com,
                       const Quat& orientation, const Vec3& velocity, const Vec3& spin) {
    btVector3 inertia(0, 0, 0);
    shape->calculateLocalInertia(mass, inertia);
    const btTransform pose(btQuaternion(orientation.x(), orientation.y(), orientation.z(),
                                        orientation.w()),
                           bt(com));
    motionStates_.push_back(std::make_unique<btDefaultMotionState>(pose));
    btRigidBody::btRigidBodyConstructionInfo info(mass, motionStates_.back().get(), shape.get(),
                                                  inertia);
    shapes_.push_back(std::move(shape));
    bodies_.push_back(std::make_unique<btRigidBody>(info));
    btRigidBody& body = *bodies_.back();
    body.setLinearVelocity(bt(velocity));
    body.setAngularVelocity(bt(spin));
    world_.addRigidBody(&body);
    return body;
  }

 private:
  btDefaultCollisionConfiguration configuration_;
  btCollisionDispatcher dispatcher_{&configuration_};
  btDbvtBroadphase broadphase_;
  btSequentialImpulseConstraintSolver solver_;
  btDiscreteDynamicsWorld world_{&dispatcher_, &broadphase_, &solver_, &configuration_};
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btMotionState>> motionStates_;
  std::vector<std::unique_ptr<btRigidBody>> bodies_;
};

// The body's own state, not its motion state's (which Bullet interpolates between substeps).
void writeBody(double t, const char* name, const btRigidBody& body) {
  const btTransform& pose = body.getCenterOfMassTransform();
  const btQuaternion q = pose.getRotation();  // (x, y, z, w)
  examples::writeTrajectoryRow(stdout, t, name, vec(pose.getOrigin()),
                               Quat(q.w(), q.x(), q.y(), q.z()), vec(body.getLinearVelocity()),
                               vec(body.getAngularVelocity()));
}

int run() {
  using examples::Ball;
  using examples::Card;
  Game game;
  btRigidBody& ball =
      game.addBody(std::make_unique<btSphereShape>(Ball::kRadius), Ball::kMass, Ball::kCentre,
                   Quat::Identity(), Ball::kVelocity, Ball::kSpin);
  btRigidBody& card = game.addBody(std::make_unique<btBoxShape>(bt(0.5 * Card::kSize)),
                                   Card::kMass, Card::centre(), Card::kOrientation, Vec3::Zero(),
                                   Card::kSpin);

  // gale's part: installs itself in the world's substep callbacks. Its frame is Bullet's body
  // frame (COM origin, principal axes: the box's own axes here).
  gale::BulletAero aero(game.world());
  aero.setWind(examples::wind());
  const gale::AeroBodyId ballAero = aero.attach(ball, Ball::aero());
  const gale::AeroBodyId cardAero = aero.attach(card, Card::aero());

  examples::writeTrajectoryHeader(stdout);
  writeBody(aero.time(), Ball::kName, ball);
  writeBody(aero.time(), Card::kName, card);
  const int frames = static_cast<int>(examples::kDuration / kFrame + 0.5);
  for (int frame = 1; frame <= frames; ++frame) {
    game.world().stepSimulation(kFrame, kMaxSubsteps, kSubstep);  // the game's frame, unchanged
    writeBody(aero.time(), Ball::kName, ball);
    writeBody(aero.time(), Card::kName, card);
  }
  if (aero.substeps() != static_cast<std::uint64_t>(4 * frames)) {
    std::fprintf(stderr, "bullet_world: %llu substeps, expected %d\n",
                 static_cast<unsigned long long>(aero.substeps()), 4 * frames);
    return 1;
  }

  // Detach before the bodies go.
  aero.detach(ballAero);
  aero.detach(cardAero);
  return std::fflush(stdout) == 0 ? 0 : 1;
}

}  // namespace

int main() {
  try {
    return run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bullet_world: %s\n", e.what());
    return 1;
  }
}
