// Compiled with dIDESINGLE, which makes ODE's headers declare dReal as float: ode_aero.h must
// build against a single-precision ODE too. This object is compiled, never linked (Debian ships
// only the double-precision library, whose symbols would take the wrong argument types).

#include "gale/ode/ode_aero.h"

static_assert(sizeof(dReal) == sizeof(float), "this check needs ODE's single-precision headers");

namespace gale {

/// Every member of OdeAero that converts to or from dReal, instantiated.
void exerciseOdeAeroInSinglePrecision(dWorldID world, dBodyID body) {
  OdeAero aero(world);
  const AeroBodyId id = aero.attach(body, SphereAero{}, Vec3(0.0, 0.0, 0.01));
  aero.apply(1.0 / 60.0);
  aero.detach(id);
}

}  // namespace gale
