// Contact scenes on two engines, compared on aggregates (contact_agreement.h).

#include "contact_agreement.h"

#include <algorithm>
#include <string>
#include <vector>

#include "cases.h"

namespace gale::validation {

const std::vector<AgreementScene>& agreementScenes() {
  static const std::vector<AgreementScene> scenes{
      {"sphere_drop", 1.0 / 60.0, 6.0, 2e-4, 1e-9,
       "vertical drops in still air: nothing pushes the balls sideways"},
      {"box01_plate", 1.0 / 60.0, 8.0, 2e-4, 0.5,
       "the plate lands on one long edge at 24 degrees and tips flat: tipping sweeps its COM "
       "by up to (w / 2)(1 - cos 24 deg) = 0.22 m and the impact leaves up to "
       "v_h^2 / (2 mu g) = 0.28 m of sliding (v_h = 1.8 m/s, mu = 0.6); how the two corners of "
       "the edge share the impact differs between the solvers, so the rest positions agree "
       "only within that 0.5 m envelope"},
  };
  return scenes;
}

std::vector<Agreement> contactAgreement(const AgreementScene& scene, const std::string& a,
                                        const std::string& b) {
  const std::string path = std::string(GALE_SOURCE_DIR) + "/scenes/" + scene.name + ".scene";
  const auto ra = measureContacts(path, a, scene.dt, scene.duration);
  const auto rb = measureContacts(path, b, scene.dt, scene.duration);
  std::vector<Agreement> out;
  const double nan = std::nan("");
  for (std::size_t i = 0; i < ra.size() && i < rb.size(); ++i) {
    const ContactAggregate &x = ra[i], &y = rb[i];
    const std::string who = x.body + ": ";
    // One step of horizontal travel: where the landing points could differ if the engines
    // answered the touch one step apart.
    const double step = std::max(x.landingVelocity.head<2>().norm(),
                                 y.landingVelocity.head<2>().norm()) * scene.dt + 1e-9;
    out.push_back({who + "first contact time (s)", x.touched ? x.firstContact : nan,
                   y.touched ? y.firstContact : nan, scene.dt + 1e-9});
    out.push_back({who + "landing COM x (m)", x.landing.x(), y.landing.x(), step});
    out.push_back({who + "landing COM y (m)", x.landing.y(), y.landing.y(), step});
    out.push_back({who + "landing COM, horizontal distance (m)", 0.0,
                   Vec3(y.landing - x.landing).head<2>().norm(), step});
    out.push_back({who + "rest COM x (m)", x.rest.x(), y.rest.x(), scene.restHorizontal});
    out.push_back({who + "rest COM y (m)", x.rest.y(), y.rest.y(), scene.restHorizontal});
    out.push_back({who + "rest COM z (m)", x.rest.z(), y.rest.z(), scene.restHeight});
    out.push_back({who + "rest COM, horizontal distance (m)", 0.0,
                   Vec3(y.rest - x.rest).head<2>().norm(), scene.restHorizontal});
  }
  return out;
}

}  // namespace gale::validation
