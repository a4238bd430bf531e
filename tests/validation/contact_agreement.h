#pragma once
/// \file
/// Contact scenes compared between two engines on aggregate measures: the time of first contact,
/// the landing point (COM at first contact) and the rest position (COM at the end). Contacts are
/// solved differently by each engine (ODE: a direct LCP on penetrating contacts; Bullet:
/// sequential impulses that also act on contacts about to close), so trajectories after a touch
/// do not agree to round-off; these measures do, within tolerances fixed by the physics of the
/// scene (docs/validation.md, "Contact scenes: aggregate agreement").

#include <cmath>
#include <string>
#include <vector>

namespace gale::validation {

/// A scene file compared on aggregates, with the tolerances that apply to it.
struct AgreementScene {
  std::string name;              ///< Scene file stem under scenes/.
  double dt = 1.0 / 60.0;        ///< s.
  double duration = 6.0;         ///< s, long enough for every body to come to rest.
  double restHeight = 2e-4;      ///< Allowed difference of the rest heights (m).
  double restHorizontal = 1e-9;  ///< Allowed horizontal distance of the rest positions (m).
  std::string why;               ///< Reason for restHorizontal.
};

/// One aggregate of one body on both engines.
struct Agreement {
  std::string quantity;    ///< "<body>: <measure> (<unit>)".
  double a = 0.0;          ///< First engine's value.
  double b = 0.0;          ///< Second engine's value.
  double tolerance = 0.0;  ///< Allowed |b - a|.
  bool passed() const {
    return std::isfinite(a) && std::isfinite(b) && std::abs(b - a) <= tolerance;
  }
};

/// The scenes compared, with their tolerances.
const std::vector<AgreementScene>& agreementScenes();

/// Runs `scene` on the engines `a` and `b` and lists, per dynamic body: the first-contact time
/// (tolerance dt: the engines may answer a touch one step apart), the landing point's
/// horizontal distance (tolerance v_h dt + 1e-9 m, v_h the faster horizontal landing speed: one
/// step of travel),
/// the rest heights (scene.restHeight) and the rest positions' horizontal distance
/// (scene.restHorizontal). Distances are listed with a = 0.
std::vector<Agreement> contactAgreement(const AgreementScene& scene, const std::string& a,
                                        const std::string& b);

}  // namespace gale::validation
