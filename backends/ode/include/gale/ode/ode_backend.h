#pragma once
/// \file
/// The Open Dynamics Engine (ODE, double precision) adapter of gale.
///
/// The adapter maps gale's body description onto ODE without computing any aerodynamics: the ODE
/// body origin is the centre of mass (ODE requires it), geoms are offset from it, and every state
/// read back is converted to the body's reference frame. No ODE header leaks through this file.

#include <memory>
#include <optional>
#include <span>
#include <string_view>

#include "gale/core/backend.h"

namespace gale {

/// A Backend driven by ODE's accurate direct solver (dWorldStep), one engine step per step().
///
/// Units are SI throughout (m, s, kg, N, rad). Many OdeBackend objects may be alive at once; ODE's
/// process-wide initialisation (dInitODE2 / dCloseODE) is reference counted across them. One
/// backend must be used by one thread at a time; different backends may run on different threads.
class OdeBackend final : public Backend {
 public:
  /// Creates an empty world: gravity (0, 0, -9.81) m/s^2, no ground, no bodies.
  OdeBackend();
  /// Destroys contacts, joints, geoms, bodies and the world, then releases ODE if it was the last.
  ~OdeBackend() override;

 private:
  struct Impl;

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

  std::unique_ptr<Impl> impl_;
};

}  // namespace gale
