#pragma once
/// \file
/// The physical validation cases, written once and used twice: the GoogleTest checks assert
/// them, and gale_validation_report prints their numbers and plots into docs/validation.md. Each
/// case compares gale (on one backend, or the engine-free core) with a reference computed
/// independently of the code under test: an analytic solution, a hand-evaluated formula, a
/// separate numerical integration written here, or a published table value with its source.

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "gale/core/backend.h"
#include "gale/core/scene.h"

namespace gale::validation {

/// One compared quantity: gale's value against a reference, with the allowed absolute error.
struct Check {
  std::string quantity;    ///< What is compared, with its unit, e.g. "period T (s)".
  double expected = 0.0;   ///< The reference value (same unit).
  double measured = 0.0;   ///< gale's value (same unit).
  double tolerance = 0.0;  ///< Allowed |measured - expected| (same unit).
  double error() const { return measured - expected; }
  bool passed() const {
    return std::isfinite(measured) && std::abs(measured - expected) <= tolerance;
  }
};

/// A line for a plot, in the case's axis units.
struct Curve {
  std::string label;                    ///< Legend text.
  bool reference = false;               ///< The reference (drawn once), not a backend's run.
  std::vector<Eigen::Vector2d> points;  ///< (x, y) samples.
};

/// What one run of a case produced.
struct Outcome {
  std::vector<Check> checks;
  std::vector<Curve> curves;
};

/// A validation case.
struct Case {
  std::string id;          ///< Short name, also the plot's file name (validation-<id>.png).
  std::string title;       ///< One line for the tables.
  std::string reference;   ///< The reference and where it comes from.
  std::string tolerance;   ///< Why the tolerance is what it is.
  bool engineFree = false; ///< Runs in the core only (no backend); run("") is called once.
  std::string xLabel;      ///< Plot x axis with unit (empty: no plot).
  std::string yLabel;      ///< Plot y axis with unit.
  Outcome (*run)(const std::string& backend) = nullptr;
  /// The test file that asserts the checks (each case is asserted in exactly one).
  std::string test = "tests/validation/validation_cases_test.cpp";
};

/// Every case, in the order the report lists them.
const std::vector<Case>& allCases();

/// The case called `id`; throws std::invalid_argument when there is none.
const Case& findCase(const std::string& id);

// ---- Contact aggregates --------------------------------------------------------------------

/// Aggregate measures of one body in a scene with contacts.
struct ContactAggregate {
  std::string body;             ///< Body name.
  bool touched = false;         ///< It met the ground or another body at all.
  double firstContact = 0.0;    ///< s: end of the first step with a contact impulse on it.
  Vec3 landing = Vec3::Zero();  ///< COM (m) at the start of that step.
  Vec3 landingVelocity = Vec3::Zero();  ///< COM velocity (m/s) at the start of that step.
  Vec3 reboundVelocity = Vec3::Zero();  ///< COM velocity (m/s) at the end of that step.
  Vec3 rest = Vec3::Zero();     ///< COM (m) at the end of the run.
  double restSpeed = 0.0;       ///< COM speed (m/s) at the end of the run.
};

/// Runs the scene file `scenePath` on `backend` for `duration` s at `dt` s and measures every
/// dynamic body. A contact impulse is detected as a change of the body's momentum over a step
/// that differs from dt (m g + aerodynamic force) by more than 1e-6 m g dt: in free flight
/// both engines reproduce that change to round-off.
std::vector<ContactAggregate> measureContacts(const std::string& scenePath,
                                              const std::string& backend, double dt,
                                              double duration);

/// Time (s) at which a sphere of radius r (m) and mass m (kg) dropped from rest with its centre
/// at z0 (m) in still sea-level air first touches z = 0, from a fourth-order Runge-Kutta
/// integration (h = 1e-5 s) of m dz''/dt'' = -m g + rho z'^2 pi r^2 C_D(Re) / 2 with Rhodes'
/// C_D(Re); `drag` false: no drag (then it equals sqrt(2 (z0 - r) / g)).
double sphereDropContactTime(double radius, double mass, double z0, bool drag);

}  // namespace gale::validation
