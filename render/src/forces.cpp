#include "gale/render/forces.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gale::render {

std::vector<Arrow> forceArrows(std::span<const ForceSample> samples, const ForceArrowStyle& style) {
  if (!(style.metresPerNewton > 0.0) || !std::isfinite(style.metresPerNewton)) {
    throw std::invalid_argument("gale::render::forceArrows: metresPerNewton must be > 0, got " +
                                std::to_string(style.metresPerNewton));
  }
  std::vector<Arrow> arrows;
  const auto add = [&](const Vec3& origin, const Vec3& force, const Vec3& color) {
    const Vec3 v = style.metresPerNewton * force;
    const double length = v.norm();
    if (!(length > 1e-9) || !std::isfinite(length)) return;
    Arrow a;
    a.origin = origin;
    a.vector = v;
    a.color = color;
    a.radius = style.radius > 0.0 ? std::min(style.radius, 0.2 * length) : 0.0;
    arrows.push_back(a);
  };
  for (const ForceSample& s : samples) {
    if (!s.point.allFinite() || !s.force.allFinite()) continue;
    const double w2 = s.relativeWind ? s.relativeWind->squaredNorm() : 0.0;
    if (w2 > 0.0 && std::isfinite(w2)) {
      const Vec3& w = *s.relativeWind;
      const Vec3 drag = (s.force.dot(w) / w2) * w;
      add(s.point, drag, style.dragColor);
      add(s.point, s.force - drag, style.liftColor);
    } else {
      add(s.point, s.force, style.forceColor);
    }
  }
  return arrows;
}

namespace {

void requireSameLength(std::size_t a, std::size_t b, const char* what) {
  if (a != b) {
    throw std::invalid_argument(std::string("gale::render::") + what + ": " + std::to_string(a) +
                                " samples for " + std::to_string(b) + " forces");
  }
}

}  // namespace

std::vector<ForceSample> aeroForceSamples(std::span<const AppliedForce> forces,
                                          std::span<const AeroSample> samples) {
  requireSameLength(samples.size(), forces.size(), "aeroForceSamples");
  std::vector<ForceSample> out(forces.size());
  for (std::size_t i = 0; i < forces.size(); ++i) {
    if (samples[i].body != forces[i].body.index) {
      throw std::invalid_argument("gale::render::aeroForceSamples: sample " + std::to_string(i) +
                                  " is of body " + std::to_string(samples[i].body) +
                                  ", its force of body " + std::to_string(forces[i].body.index));
    }
    out[i].point = forces[i].point;
    out[i].force = forces[i].force;
    out[i].relativeWind = samples[i].relativeWind;
  }
  return out;
}

void carryWithBodies(std::span<ForceSample> samples, std::span<const AppliedForce> forces,
                     std::span<const BodyState> before, std::span<const BodyState> after) {
  requireSameLength(samples.size(), forces.size(), "carryWithBodies");
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const std::size_t b = forces[i].body.index;
    if (b >= before.size() || b >= after.size()) continue;
    const BodyState& s0 = before[b];
    const BodyState& s1 = after[b];
    const Vec3 local = s0.orientation.normalized().conjugate() * (samples[i].point - s0.position);
    samples[i].point = s1.orientation.normalized() * local + s1.position;
  }
}

}  // namespace gale::render
