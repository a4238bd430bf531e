#pragma once
/// \file
/// The property the scene-loader fuzz target checks on every input. The loader tests run it on
/// the shipped scenes and the bad-file corpus too, so a normal build checks it on every seed.
///
/// For any text, parseScene must either throw SceneError with well-formed diagnostics, or return
/// a scene that keeps the loader's promises (finite numbers, positive masses and inertias, unit
/// rotations and axes, joints that name two different existing bodies, counts within the
/// limits) and that writeScene writes back as text that loads again to the same scene.

#include <algorithm>
#include <cmath>
#include <exception>
#include <new>
#include <string>
#include <string_view>

#include "gale/loaders/scene_loader.h"
#include "gale/loaders/scene_writer.h"

namespace gale::fuzz {

namespace detail {

inline bool finite(const Vec3& v) { return v.allFinite(); }
inline bool unit(const Vec3& v) { return v.allFinite() && std::abs(v.norm() - 1.0) < 1e-9; }

// "" when the body keeps the loader's promises, else what it breaks.
inline std::string bodyProblem(const BodySpec& b, const SceneLimits& limits) {
  if (b.name.empty() || b.name.size() > std::min(limits.nameLength, kMaxSceneNameLength))
    return "bad name length";
  if (!std::isfinite(b.mass) || !(b.mass > 0.0)) return "mass not finite > 0";
  if (!b.inertia.allFinite() || !(b.inertia.diagonal().minCoeff() > 0.0)) return "inertia not finite > 0";
  if (!finite(b.position) || !finite(b.comOffset) || !finite(b.linearVelocity) ||
      !finite(b.angularVelocity))
    return "non-finite vector";
  if (!b.orientation.coeffs().allFinite() || std::abs(b.orientation.norm() - 1.0) > 1e-9)
    return "rotation not a unit quaternion";
  if (!finite(b.color) || b.color.minCoeff() < 0.0 || b.color.maxCoeff() > 1.0) return "bad colour";
  const Shape& s = b.shape;
  switch (s.type) {
    case ShapeType::Box:
      if (!finite(s.size) || !(s.size.minCoeff() > 0.0)) return "bad box size";
      break;
    case ShapeType::Sphere:
      if (!std::isfinite(s.radius) || !(s.radius > 0.0)) return "bad sphere radius";
      break;
    case ShapeType::Cylinder:
      if (!std::isfinite(s.radius) || !(s.radius > 0.0) || !std::isfinite(s.length) ||
          !(s.length > 0.0))
        return "bad cylinder size";
      break;
  }
  return {};
}

inline std::string sceneProblem(const Scene& scene, const SceneLimits& limits) {
  if (scene.bodies.size() > std::min(limits.bodies, kMaxSceneBodies)) return "more bodies than the limit";
  if (scene.joints.size() > std::min(limits.joints, kMaxSceneJoints)) return "more joints than the limit";
  if (scene.world.wind.gusts.size() > std::min(limits.gusts, kMaxSceneGusts)) return "more gusts than the limit";
  for (const BodySpec& b : scene.bodies)
    if (std::string p = bodyProblem(b, limits); !p.empty()) return "body '" + b.name + "': " + p;
  for (const JointSpec& j : scene.joints) {
    if (j.body1 >= scene.bodies.size()) return "joint body1 out of range";
    if (j.body2 && (*j.body2 >= scene.bodies.size() || *j.body2 == j.body1))
      return "joint body2 out of range or equal to body1";
    if (!finite(j.anchor) || !unit(j.axis)) return "joint anchor or axis not finite / unit";
    if (j.limits && !(j.limits->lower <= j.limits->upper)) return "hinge limits reversed";
  }
  const Fluid& f = scene.world.fluid;
  if (!(f.density > 0.0) || !(f.viscosity > 0.0) || !std::isfinite(f.density) ||
      !std::isfinite(f.viscosity))
    return "fluid not finite > 0";
  if (!finite(scene.world.gravity) || !finite(scene.world.wind.velocity)) return "non-finite world vector";
  if (scene.camera && (!finite(scene.camera->eye) || !finite(scene.camera->target)))
    return "non-finite camera";
  return {};
}

}  // namespace detail

/// Loads `text` within `limits` and checks the property above: "" when it holds, else what went
/// wrong. The fuzz target lowers the body limit (a million-body Emitter is valid, and slow).
inline std::string checkSceneText(std::string_view text, const SceneLimits& limits = {}) {
  const std::string source = "fuzz.scene";
  LoadedScene loaded;
  try {
    loaded = parseScene(text, source, limits);
  } catch (const SceneError& e) {
    if (e.errors().empty()) return "SceneError without diagnostics";
    if (e.errors().size() > std::max<std::size_t>(limits.errors, 1) + 1) return "more diagnostics than the limit";
    for (const SceneDiagnostic& d : e.errors()) {
      if (d.text.empty() || d.line < 0) return "empty diagnostic or negative line";
      if (d.text.size() > 1024) return "diagnostic longer than 1024 characters: " + d.text.substr(0, 200);
      if (d.text.find('\n') != std::string::npos || d.text.find('\0') != std::string::npos)
        return "diagnostic with a line break or NUL: " + d.text;
    }
    return {};
  } catch (const std::bad_alloc&) {
    return "std::bad_alloc";
  } catch (const std::exception& e) {
    return std::string("unexpected exception: ") + e.what();
  }
  if (std::string p = detail::sceneProblem(loaded.scene, limits); !p.empty()) return "accepted scene: " + p;

  // Written out and read back, the scene must load, and write out the same again.
  const std::string written = sceneText(loaded.scene);
  std::string rewritten;
  try {
    rewritten = sceneText(parseScene(written, source, limits).scene);
  } catch (const SceneError& e) {
    return std::string("the written scene does not load:\n") + e.what() + "\n--- written:\n" + written;
  }
  if (rewritten != written)
    return "the written scene reads back differently:\n--- first:\n" + written + "\n--- second:\n" +
           rewritten;
  return {};
}

}  // namespace gale::fuzz
