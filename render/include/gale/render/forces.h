#pragma once
/// \file
/// Aerodynamic forces made visible: from the forces a Simulation handed to its engine to arrows
/// the renderer draws (gale::render::Arrow), split into drag and lift along the relative wind the
/// simulation evaluated them with.

#include <optional>
#include <span>
#include <vector>

#include "gale/core/aero_world.h"
#include "gale/core/backend.h"
#include "gale/core/math.h"
#include "gale/render/renderer.h"

namespace gale::render {

/// One force to show.
struct ForceSample {
  Vec3 point = Vec3::Zero();  ///< Where it acts, world (m).
  Vec3 force = Vec3::Zero();  ///< World (N).
  /// The air's velocity relative to the point (m/s, world) the force was computed with; when
  /// given (and not zero) the arrow is split into drag and lift.
  std::optional<Vec3> relativeWind;
};

/// Colours and scale of force arrows.
struct ForceArrowStyle {
  double metresPerNewton = 1.0;  ///< Arrow length per unit force (m/N, > 0).
  /// Shaft radius (m) of every arrow; <= 0: each arrow's automatic radius (Arrow::radius).
  /// Arrows shorter than 5 radii get a radius of a fifth of their length.
  double radius = 0.0;
  Vec3 dragColor = Vec3(0.95, 0.22, 0.05);   ///< Drag component (linear RGB).
  Vec3 liftColor = Vec3(0.05, 0.40, 0.95);   ///< Lift component (linear RGB).
  Vec3 forceColor = Vec3(0.95, 0.70, 0.05);  ///< Unsplit force (linear RGB).
};

/// Arrows from each sample's point. With a relative wind w (|w| > 0) a force F becomes two
/// arrows: drag, its component along w, ((F . w) / |w|^2) w, and lift, the rest F - drag (each
/// drawn when longer than 1e-9 m); without one, a single arrow in `forceColor`. Non-finite
/// samples are skipped. Throws std::invalid_argument when metresPerNewton is not > 0.
std::vector<Arrow> forceArrows(std::span<const ForceSample> samples, const ForceArrowStyle& style);

/// The arrows of one simulation step, from what the simulation computed: `forces` is
/// Simulation::lastAeroForces() and `samples` Simulation::lastAeroSamples() of the same step
/// (same length and order, samples[i].body == forces[i].body.index). Sample i acts at
/// forces[i].point (world m, the centre of force at the start of the step), its force is
/// forces[i].force (world N), the stabilised force handed to the engine, i.e. what moved the
/// bodies, not the unstabilised load samples[i].load.force; its relative wind is
/// samples[i].relativeWind (world m/s), the one the primitive was evaluated with, along which
/// forceArrows splits the force into drag and lift. The result does not refer to the inputs.
/// Throws std::invalid_argument when the spans differ in length or in body order.
std::vector<ForceSample> aeroForceSamples(std::span<const AppliedForce> forces,
                                          std::span<const AeroSample> samples);

/// Keeps arrows on their bodies in a picture of the end of the step: samples[i].point, a point
/// of body forces[i].body at its pose in `before` (world m), is moved rigidly with that body to
/// its pose in `after` (reference position m and orientation, world frame); force and relative
/// wind vectors are unchanged. Points of bodies outside either span are left where they are.
/// `samples` and `forces` are aeroForceSamples' output and input (same length, else
/// std::invalid_argument).
void carryWithBodies(std::span<ForceSample> samples, std::span<const AppliedForce> forces,
                     std::span<const BodyState> before, std::span<const BodyState> after);

}  // namespace gale::render
