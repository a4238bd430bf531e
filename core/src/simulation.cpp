#include "gale/core/simulation.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <utility>

namespace gale {

namespace {

// The first non-finite quantity of a state, if any (checked in the order the message names).
std::optional<FaultQuantity> nonFinite(const BodyState& s) {
  if (!s.position.allFinite() || !s.com.allFinite()) return FaultQuantity::Position;
  if (!s.orientation.coeffs().allFinite()) return FaultQuantity::Orientation;
  if (!s.linearVelocity.allFinite()) return FaultQuantity::LinearVelocity;
  if (!s.angularVelocity.allFinite()) return FaultQuantity::AngularVelocity;
  return std::nullopt;
}

void setValue(NumericalFault& f, const Vec3& v) {
  f.value = {v.x(), v.y(), v.z(), 0.0};
  f.valueSize = 3;
}

}  // namespace

Simulation::Simulation(Scene scene, Backend& backend, SimulationOptions options)
    : scene_(std::move(scene)), backend_(backend), options_(options), aero_(scene_) {
  if (backend_.bodyCount() != 0) throw std::invalid_argument("Simulation needs an empty backend");
  buildScene(scene_, backend_);
  samples_.reserve(aero_.bindingCount());
  forces_.reserve(aero_.bindingCount());
  states_.resize(scene_.bodies.size());
  next_.resize(scene_.bodies.size());
  backend_.readStates(states_);
}

void Simulation::stop(NumericalFault fault) {
  fault.bodyName = fault.body < scene_.bodies.size() ? scene_.bodies[fault.body].name : "?";
  fault.step = steps_ + 1;
  fault.time = time_;
  if (fault.body < states_.size()) fault.lastFinite = states_[fault.body];
  samples_.clear();
  forces_.clear();
  fault_ = fault;
  throw NumericalFaultError(std::move(fault));
}

void Simulation::step(double dt) {
  if (fault_) {
    throw std::logic_error("Simulation stopped at step " + std::to_string(fault_->step) +
                           " by a numerical fault and cannot step again");
  }
  if (!(dt > 0.0)) throw std::invalid_argument("time step must be > 0");
  using Clock = std::chrono::steady_clock;
  Clock::time_point t0, t1;
  if (options_.timing) t0 = Clock::now();
  aero_.forces(states_, time_, dt, options_.stabilise, samples_, forces_);
  // One finite check per force, before the engine can see it.
  for (const AppliedForce& f : forces_) {
    const bool forceOk = f.force.allFinite();
    if (!forceOk || !f.point.allFinite()) {
      NumericalFault fault;
      fault.body = f.body.index;
      fault.dt = dt;
      fault.quantity = forceOk ? FaultQuantity::AeroPoint : FaultQuantity::AeroForce;
      setValue(fault, forceOk ? f.point : f.force);
      stop(std::move(fault));
    }
  }
  backend_.addForces(forces_);
  if (options_.timing) t1 = Clock::now();
  backend_.step(dt);
  backend_.readStates(next_);
  // One finite check per body; the states are kept only when all of them pass.
  for (std::size_t i = 0; i < next_.size(); ++i) {
    if (const std::optional<FaultQuantity> bad = nonFinite(next_[i])) {
      const BodyState& s = next_[i];
      NumericalFault fault;
      fault.body = i;
      fault.dt = dt;
      fault.quantity = *bad;
      switch (*bad) {
        case FaultQuantity::Position: setValue(fault, s.com.allFinite() ? s.position : s.com); break;
        case FaultQuantity::Orientation:
          fault.value = {s.orientation.w(), s.orientation.x(), s.orientation.y(),
                         s.orientation.z()};
          fault.valueSize = 4;
          break;
        case FaultQuantity::LinearVelocity: setValue(fault, s.linearVelocity); break;
        default: setValue(fault, s.angularVelocity); break;
      }
      stop(std::move(fault));
    }
  }
  std::copy(next_.begin(), next_.end(), states_.begin());
  // Compensated sum: after n equal steps the time is n dt to the last bit, not n rounding errors.
  const double y = dt - timeCarry_;
  const double t = time_ + y;
  timeCarry_ = (t - time_) - y;
  time_ = t;
  ++steps_;
  if (options_.timing) {
    const Clock::time_point t2 = Clock::now();
    timing_.aeroSeconds += std::chrono::duration<double>(t1 - t0).count();
    timing_.engineSeconds += std::chrono::duration<double>(t2 - t1).count();
    ++timing_.steps;
  }
}

}  // namespace gale
