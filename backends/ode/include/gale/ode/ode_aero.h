#pragma once
/// \file
/// Aerodynamics for bodies a game created in its own ODE world (header-only; the program links
/// its own ODE, single or double precision).
///
/// \code
///   gale::OdeAero aero(world);                                    // world: the game's dWorldID
///   gale::SphereAero sphere;
///   sphere.params.radius = 0.11;                                  // m
///   gale::AeroBodyId ball = aero.attach(body, sphere);            // body: the game's dBodyID
///   aero.setWind(wind);
///   for (;;) {                                                    // the game loop
///     aero.apply(dt);                                             // forces for this step
///     dWorldStep(world, dt);                                      // or dWorldQuickStep
///   }
///   aero.detach(ball);                                            // before dBodyDestroy(body)
/// \endcode
///
/// Call order: apply(dt) once before every dWorldStep / dWorldQuickStep, with the dt of that step.
/// ODE zeroes every body's force and torque accumulators at the end of each step, so the forces
/// apply() adds act during exactly the next step; a step taken without apply() has no
/// aerodynamics. apply() only adds to the accumulators: forces the game adds itself, before or
/// after it, act as well.
///
/// Frames: ODE requires the centre of mass at the body origin, so the ODE body frame (origin at
/// the COM, axes the body's) is the reference frame of gale's aerodynamics: a primitive's centre,
/// a plate's normal and in-plane axis and a cylinder's axis are given in it, and
/// BodyState::position == BodyState::com == dBodyGetPosition.
///
/// Spinning bodies: ODE's default orientation update is first order in omega dt, which slows and
/// skews the spin of a ball or a disc turning by radians per step. Turn on
/// dBodySetFiniteRotationMode(body, 1) for every spinning aerodynamic body (gale's own OdeBackend
/// does it for every body).
///
/// Disabled bodies: an auto-disabled (or dBodyDisable'd) body does not move, but ODE keeps
/// accumulating the forces added to it and applies them all once it is enabled again. apply()
/// therefore never adds a force to a disabled body: it enables the body when the relative wind
/// at any of its primitives is faster than wakeSpeed() (0.1 m/s by default), and otherwise leaves
/// it disabled and untouched. Simplest is to keep auto-disable off for aerodynamic bodies
/// (dBodySetAutoDisableFlag(body, 0), ODE's default).
///
/// Lifetimes: the ODE world must outlive every call of attach() and apply(); OdeAero touches ODE
/// in those two calls only (not in detach() or its destructor). Detach a body before
/// dBodyDestroy() (and before dWorldDestroy() destroys it), or apply() reads freed memory.
///
/// Precision: dReal may be float or double; every value crossing to and from ODE is converted
/// explicitly. gale computes in double either way.

#include <ode/ode.h>

#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <vector>

#include "gale/core/aero_world.h"

namespace gale {

namespace ode_detail {

inline Vec3 toVec3(const dReal* v) {
  return Vec3(static_cast<double>(v[0]), static_cast<double>(v[1]), static_cast<double>(v[2]));
}

/// ODE quaternions are (w, x, y, z), as is Eigen's four-scalar constructor.
inline Quat toQuat(const dReal* q) {
  return Quat(static_cast<double>(q[0]), static_cast<double>(q[1]), static_cast<double>(q[2]),
              static_cast<double>(q[3]));
}

/// dMass::I is a 3x4 row-major matrix (ODE's dMatrix3), about the body origin (the COM).
inline Mat3 inertiaOf(const dMass& m) {
  Mat3 inertia;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) inertia(r, c) = static_cast<double>(m.I[4 * r + c]);
  return inertia;
}

/// The state of an ODE body in its own frame (origin at the COM).
inline BodyState stateOf(dBodyID body) {
  BodyState s;
  s.com = toVec3(dBodyGetPosition(body));
  s.position = s.com;
  s.orientation = toQuat(dBodyGetQuaternion(body));
  s.linearVelocity = toVec3(dBodyGetLinearVel(body));
  s.angularVelocity = toVec3(dBodyGetAngularVel(body));
  return s;
}

}  // namespace ode_detail

/// Attaches gale's aerodynamics (an AeroWorld it owns) to bodies of a game's own ODE world.
/// Movable, not copyable. Not thread-safe: one object is used from one thread at a time (the ODE
/// world too).
class OdeAero {
 public:
  /// Aerodynamics for the bodies of `world`. `settings`: fluid, up direction, stabilisation; its
  /// gravity is replaced by the world's (dWorldGetGravity) at every apply().
  explicit OdeAero(dWorldID world, const AeroWorldSettings& settings = {})
      : world_(world), aero_(settings) {
    if (!world) throw std::invalid_argument("OdeAero: null ODE world");
  }
  // A copy would push the same bodies a second time.
  OdeAero(const OdeAero&) = delete;
  OdeAero& operator=(const OdeAero&) = delete;
  OdeAero(OdeAero&&) = default;
  OdeAero& operator=(OdeAero&&) = default;

  /// Attaches a primitive to `body`, a dynamic body of this world whose mass is set. `center`
  /// (m) is the primitive's centre in the ODE body frame (origin at the COM); the primitive's
  /// axes are in that frame too. Mass (kg) and inertia (kg m^2, about the COM) are read now
  /// from dBodyGetMass: after dBodySetMass, detach and attach again. A body may carry several
  /// primitives. Throws std::invalid_argument for a null body, a body of another world, or what
  /// AeroWorld::add rejects (bad sizes, a non-positive mass or inertia).
  AeroBodyId attach(dBodyID body, const AeroPrimitive& primitive,
                    const Vec3& center = Vec3::Zero()) {
    if (!body) throw std::invalid_argument("OdeAero::attach: null body");
    if (dBodyGetWorld(body) != world_)
      throw std::invalid_argument("OdeAero::attach: the body belongs to another ODE world");
    dMass mass;
    dBodyGetMass(body, &mass);
    const AeroBodyDesc desc{primitive, center, static_cast<double>(mass.mass),
                            ode_detail::inertiaOf(mass)};
    // The state table is indexed by the handle's slot, known once the body is added.
    const AeroBodyId id = aero_.add(BodyId{0}, desc);
    aero_.setBody(id, BodyId{id.index});
    if (bodies_.size() <= id.index) {
      bodies_.resize(id.index + 1, nullptr);
      states_.resize(id.index + 1);
    }
    bodies_[id.index] = body;
    return id;
  }

  /// Detaches a primitive; its handle never becomes valid again. Does not touch ODE. Throws
  /// std::invalid_argument for a null, detached or foreign handle.
  void detach(AeroBodyId id) {
    aero_.remove(id);
    bodies_[id.index] = nullptr;
  }

  /// True while `id` is attached.
  bool attached(AeroBodyId id) const { return aero_.contains(id); }
  /// The ODE body of an attached primitive. Throws like detach().
  dBodyID body(AeroBodyId id) const {
    aero_.body(id);  // validates the handle
    return bodies_[id.index];
  }
  /// Number of attached primitives.
  std::size_t size() const { return aero_.size(); }

  /// Computes the aerodynamic forces for the next ODE step of `dt` seconds (finite, > 0) from the
  /// bodies' current states and adds them with dBodyAddForceAtPos (world force at a world point);
  /// then advances time() by dt. Call it once before each dWorldStep / dWorldQuickStep. World
  /// gravity is read anew each call. Disabled bodies: see the file comment. A non-finite force
  /// (from a non-finite body state) is never handed to ODE; it is counted in nonFiniteForces().
  void apply(double dt) {
    if (!(dt > 0.0) || !std::isfinite(dt))
      throw std::invalid_argument("OdeAero::apply: dt must be finite and > 0 (s)");
    refreshGravity();
    for (std::size_t i = 0; i < bodies_.size(); ++i)
      if (bodies_[i]) states_[i] = ode_detail::stateOf(bodies_[i]);
    aero_.computeForces(states_, time_, dt, forces_, &samples_);
    wakeWindyBodies();
    addForces();
    time_ += dt;
  }

  /// Simulated time (s) the next apply() evaluates the wind at: the sum of the dt of every
  /// apply() since construction or the last setTime().
  double time() const { return time_; }
  void setTime(double t) { time_ = t; }

  /// Relative wind speed (m/s, >= 0) above which apply() enables a disabled body.
  double wakeSpeed() const { return wakeSpeed_; }
  void setWakeSpeed(double speed) {
    if (!(speed >= 0.0) || !std::isfinite(speed))
      throw std::invalid_argument("OdeAero::setWakeSpeed: speed must be finite and >= 0 (m/s)");
    wakeSpeed_ = speed;
  }

  /// The wind (m/s, world), from the next apply() on.
  void setWind(const Wind& wind) { aero_.setWind(wind); }
  /// The fluid (density kg/m^3, viscosity Pa s), from the next apply() on.
  void setFluid(const Fluid& fluid) { aero_.setFluid(fluid); }
  /// The up direction for wind shear and turbulence; empty: against the world's gravity.
  void setUp(std::optional<Vec3> up) { aero_.setUp(up); }
  /// Linearly implicit forces (on by default; docs/aerodynamics.md, "Stability").
  void setStabilise(bool stabilise) { aero_.setStabilise(stabilise); }
  /// The aerodynamic world, for reading (wind, fluid, settings, descriptions).
  const AeroWorld& aero() const { return aero_; }

  /// The forces (N at world points, m) computed by the last apply(), one per primitive, including
  /// those not handed over (disabled body, non-finite). AppliedForce::body.index is the
  /// primitive's AeroBodyId::index.
  std::span<const AppliedForce> lastForces() const { return forces_; }
  /// Forces not handed to ODE because they were not finite, since construction.
  std::uint64_t nonFiniteForces() const { return nonFinite_; }

 private:
  void refreshGravity() {
    dVector3 g;
    dWorldGetGravity(world_, g);
    const Vec3 gravity = ode_detail::toVec3(g);
    if (gravity != aero_.settings().gravity) aero_.setGravity(gravity);
  }

  // Before any force is added, so that every primitive of a body woken here pushes it.
  void wakeWindyBodies() {
    const double wake2 = wakeSpeed_ * wakeSpeed_;
    for (std::size_t k = 0; k < forces_.size(); ++k) {
      dBodyID body = bodies_[forces_[k].body.index];
      if (!dBodyIsEnabled(body) && samples_[k].relativeWind.squaredNorm() > wake2)
        dBodyEnable(body);
    }
  }

  void addForces() {
    for (const AppliedForce& f : forces_) {
      dBodyID body = bodies_[f.body.index];
      if (!dBodyIsEnabled(body)) continue;  // it would keep the force until enabled
      if (!f.force.allFinite() || !f.point.allFinite()) {
        ++nonFinite_;
        continue;
      }
      dBodyAddForceAtPos(body, static_cast<dReal>(f.force.x()), static_cast<dReal>(f.force.y()),
                         static_cast<dReal>(f.force.z()), static_cast<dReal>(f.point.x()),
                         static_cast<dReal>(f.point.y()), static_cast<dReal>(f.point.z()));
    }
  }

  dWorldID world_;
  AeroWorld aero_;
  std::vector<dBodyID> bodies_;     ///< By handle slot; null where nothing is attached.
  std::vector<BodyState> states_;   ///< By handle slot (holes are never read).
  std::vector<AppliedForce> forces_;
  std::vector<AeroSample> samples_;
  double time_ = 0.0;
  double wakeSpeed_ = 0.1;
  std::uint64_t nonFinite_ = 0;
};

}  // namespace gale
