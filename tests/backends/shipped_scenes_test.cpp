// Every shipped scene runs on every compiled backend (shortened to 1.5 s at the default 60 Hz
// step) without a numerical fault (a non-finite force or state), with unit orientations and
// without bodies flying off.

#include <algorithm>
#include <filesystem>
#include <tuple>
#include <string>

#include <gtest/gtest.h>

#include "gale/core/simulation.h"
#include "gale/loaders/scene_loader.h"
#include "gale/backends/registry.h"

namespace gale {
namespace {

std::vector<std::string> shippedScenes() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(std::string(GALE_SOURCE_DIR) + "/scenes"))
    if (e.path().extension() == ".scene") out.push_back(e.path().stem().string());
  std::sort(out.begin(), out.end());
  return out;
}

class ShippedScene : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(ShippedScene, RunsBoundedOnTheBackend) {
  const auto& [scene, backendName] = GetParam();
  const Scene s =
      loadSceneFile(std::string(GALE_SOURCE_DIR) + "/scenes/" + scene + ".scene").scene;
  auto backend = createBackend(backendName);
  Simulation sim(s, *backend);
  for (int i = 0; i < 90; ++i) {
    // A non-finite force or state read back makes the step throw NumericalFaultError, whose
    // message names the body, the quantity and the step: that is the finiteness check.
    ASSERT_NO_THROW(sim.step(1.0 / 60.0)) << "at step " << i;
    for (std::size_t b = 0; b < s.bodies.size(); ++b) {
      const BodyState& st = sim.states()[b];
      ASSERT_NEAR(st.orientation.norm(), 1.0, 1e-6) << s.bodies[b].name << " at step " << i;
      ASSERT_LT(st.linearVelocity.norm(), 200.0) << s.bodies[b].name << " at step " << i;
      ASSERT_LT(st.angularVelocity.norm(), 1000.0) << s.bodies[b].name << " at step " << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(All, ShippedScene,
                         ::testing::Combine(::testing::ValuesIn(shippedScenes()),
                                            ::testing::ValuesIn(availableBackends())),
                         [](const auto& param) {
                           return std::get<0>(param.param) + "_" + std::get<1>(param.param);
                         });

}  // namespace
}  // namespace gale
