#include "fake_backend.h"

#include <limits>

namespace gale::testing {

void FakeBackend::doCreateBody(const BodyDesc& desc, std::uint32_t slot) {
  Body body;
  body.state = BodyState{desc.position, desc.orientation,
                         desc.position + desc.orientation * desc.comOffset, desc.linearVelocity,
                         desc.angularVelocity};
  body.comOffset = desc.comOffset;
  if (!desc.isStatic) {
    body.inverseMass = 1.0 / desc.mass;
    body.inverseInertia = desc.inertia.inverse();
  }
  storeAt(bodies_, slot, body);
}

void FakeBackend::doSetBodyState(std::uint32_t slot, const BodyState& state) {
  bodies_[slot].state = state;
}

void FakeBackend::doAddForces(std::span<const AppliedForce> batch) {
  ++forceBatches;
  forcesSeen += batch.size();
  if (options.record) forces.insert(forces.end(), batch.begin(), batch.end());
  if (!options.applyForces) return;
  for (const AppliedForce& f : batch) {
    Body& body = bodies_[f.body.index];
    body.force += f.force;
    body.torque += (f.point - body.state.com).cross(f.force);
  }
}

void FakeBackend::integrate(Body& body, double dt) const {
  BodyState& s = body.state;
  const Mat3 rotation = s.orientation.toRotationMatrix();
  const Mat3 worldInverseInertia = rotation * body.inverseInertia * rotation.transpose();
  s.linearVelocity += dt * (gravity + body.inverseMass * body.force);
  s.angularVelocity += dt * (worldInverseInertia * body.torque);
  s.com += dt * s.linearVelocity;
  // Only turn when spinning: the axis of a zero rotation is undefined.
  const double angle = dt * s.angularVelocity.norm();
  if (angle > 0.0)
    s.orientation = (Quat(Eigen::AngleAxisd(angle, s.angularVelocity.normalized())) *
                     s.orientation).normalized();
  s.position = s.com - s.orientation * body.comOffset;
}

void FakeBackend::doStep(double dt) {
  ++steps;
  if (options.record) stepSizes.push_back(dt);
  for (Body& body : bodies_) {
    if (options.moves && body.inverseMass > 0.0) integrate(body, dt);
    body.force.setZero();
    body.torque.setZero();
  }
  if (steps >= options.nonFiniteFromStep) {
    bodies_[options.nonFiniteBody].state.angularVelocity.y() =
        std::numeric_limits<double>::quiet_NaN();
  }
}

void FakeBackend::doReadStates(std::span<BodyState> out) const {
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = bodies_[i].state;
}

}  // namespace gale::testing
