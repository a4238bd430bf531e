#pragma once
/// \file
/// An in-memory Backend for tests that need no real engine: free rigid bodies under gravity and
/// the forces handed in, integrated with semi-implicit Euler; no contacts, joints accepted and
/// ignored. Knobs let a test hold the bodies still, record what it is handed, or have the
/// "engine" return a non-finite state. World frame and SI throughout (m, m/s, rad/s, N, kg).

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "gale/core/backend.h"

namespace gale::testing {

/// How a FakeBackend behaves.
struct FakeOptions {
  /// False: the bodies keep their states (only setBodyState moves them); a step still counts.
  bool moves = true;
  /// False: the forces handed in are counted (and recorded) but do not accelerate the bodies.
  bool applyForces = true;
  /// True: keep every force handed in and every step's dt (FakeBackend::forces, stepSizes).
  /// Allocates during steps.
  bool record = false;
  /// From this step number (1 = the first step) on, body slot `nonFiniteBody` is reported with
  /// a NaN y angular velocity (rad/s), as an engine that blew up would. Default: never.
  int nonFiniteFromStep = 1 << 30;
  std::uint32_t nonFiniteBody = 0;  ///< Slot of the body made non-finite.
};

/// A configurable fake engine. Without FakeOptions::record a step allocates nothing (every
/// per-body buffer is sized when the body is created). Lives as long as the test holds it.
class FakeBackend final : public Backend {
 public:
  explicit FakeBackend(const FakeOptions& knobs = {}) : options(knobs) {}

  FakeOptions options;  ///< May be changed between steps.

  // --- What was seen ---
  int steps = 0;                     ///< Steps taken.
  int forceBatches = 0;              ///< addForces batches that reached the engine.
  std::size_t forcesSeen = 0;        ///< Forces handed in, over all batches.
  std::vector<AppliedForce> forces;  ///< With FakeOptions::record: every force handed in, in order.
  std::vector<double> stepSizes;     ///< With FakeOptions::record: every step's dt (s).
  Vec3 gravity = Vec3(0.0, 0.0, -9.81);  ///< As last set (m/s^2).

 private:
  /// Per body slot: what the integrator needs besides the state.
  struct Body {
    BodyState state;
    Vec3 comOffset = Vec3::Zero();       ///< COM in the reference frame (m).
    double inverseMass = 0.0;            ///< 1/kg; 0 for a static body.
    Mat3 inverseInertia = Mat3::Zero();  ///< About the COM, reference-frame axes (1/(kg m^2)).
    Vec3 force = Vec3::Zero();           ///< Sum for the coming step (N).
    Vec3 torque = Vec3::Zero();          ///< About the COM, for the coming step (N m).
  };

  std::string_view doName() const override { return "fake"; }
  BackendCapabilities doCapabilities() const override { return {}; }
  void doSetGravity(const Vec3& g) override { gravity = g; }
  void doSetGround(const GroundDesc&) override {}
  void doCreateBody(const BodyDesc& desc, std::uint32_t slot) override;
  void doRemoveBody(std::uint32_t) override {}
  void doSetBodyState(std::uint32_t slot, const BodyState& state) override;
  void doCreateBallJoint(BodyId, BodyId, const Vec3&, std::uint32_t) override {}
  void doRemoveJoint(std::uint32_t) override {}
  void doAddForces(std::span<const AppliedForce> batch) override;
  void doStep(double dt) override;
  void doReadStates(std::span<BodyState> out) const override;
  BodyState doState(BodyId body) const override { return bodies_[body.index].state; }

  /// One semi-implicit Euler step of one dynamic body: velocities first, then the pose.
  void integrate(Body& body, double dt) const;

  std::vector<Body> bodies_;
};

}  // namespace gale::testing
