#pragma once
/// \file
/// The Bullet Physics adapter (double-precision build, pkg-config `bullet-float64`).
///
/// This header exposes no Bullet type: the engine objects live behind a pimpl, so only
/// bullet_backend.cpp needs Bullet's headers and BT_USE_DOUBLE_PRECISION.

#include <memory>
#include <optional>
#include <span>
#include <string_view>

#include "gale/core/backend.h"

namespace gale {

/// A gale::Backend driving one btDiscreteDynamicsWorld.
///
/// Bodies become btRigidBody objects whose origin is the centre of mass and whose axes are the
/// principal axes of the given inertia tensor; the shape is a one-child btCompoundShape placed
/// accordingly, and states are converted back to the reference frame on read. step(dt) is exactly
/// one Bullet step of dt seconds. All units are SI (m, s, kg, N, rad).
class BulletBackend final : public Backend {
 public:
  /// Creates an empty world with gravity (0, 0, -9.81) m/s^2 and no ground.
  BulletBackend();
  /// Destroys constraints, bodies, shapes, then the world and its helpers, in that order.
  ~BulletBackend() override;

 private:
  std::string_view doName() const override;
  BackendCapabilities doCapabilities() const override;
  void doSetGravity(const Vec3& gravity) override;
  void doSetGround(const GroundDesc& ground) override;
  BodyId doCreateBody(const BodyDesc& desc) override;
  JointId doCreateBallJoint(BodyId a, BodyId b, const Vec3& worldAnchor) override;
  JointId doCreateHingeJoint(BodyId a, BodyId b, const Vec3& worldAnchor, const Vec3& worldAxis,
                             std::optional<HingeLimits> limits) override;
  JointId doCreateFixedJoint(BodyId a, BodyId b) override;
  void doAddForces(std::span<const AppliedForce> forces) override;
  void doStep(double dt) override;
  void doReadStates(std::span<BodyState> out) const override;
  BodyState doState(BodyId body) const override;

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gale
