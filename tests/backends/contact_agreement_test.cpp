// Scenes with contacts on two engines, compared on aggregate measures instead of step by step:
// the time of first contact, the landing point (COM at first contact) and the rest position
// (COM at the end). Tolerances come from the physics of each scene (contact_agreement.h,
// docs/validation.md, "Contact scenes: aggregate agreement"); each engine is also checked
// against the free-fall and rest references of sphere_drop (the contact_sphere_drop case).

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cases.h"
#include "contact_agreement.h"
#include "gale/backends/registry.h"

namespace gale {
namespace {

using validation::Agreement;
using validation::AgreementScene;

void expectAgreement(const std::string& sceneName) {
  const std::vector<std::string> names = availableBackends();
  if (names.size() < 2) GTEST_SKIP() << "needs two compiled backends";
  for (const AgreementScene& s : validation::agreementScenes()) {
    if (s.name != sceneName) continue;
    for (std::size_t k = 1; k < names.size(); ++k) {
      const std::vector<Agreement> rows = validation::contactAgreement(s, names[0], names[k]);
      ASSERT_FALSE(rows.empty());
      for (const Agreement& g : rows)
        EXPECT_TRUE(g.passed()) << s.name << ", " << g.quantity << ": " << names[0] << " " << g.a
                                << ", " << names[k] << " " << g.b << ", tolerance "
                                << g.tolerance;
    }
    return;
  }
  FAIL() << "no agreement scene " << sceneName;
}

TEST(ContactAgreement, SphereDropAgreesBetweenEngines) { expectAgreement("sphere_drop"); }

TEST(ContactAgreement, Box01PlateAgreesBetweenEngines) { expectAgreement("box01_plate"); }

class ContactReference : public ::testing::TestWithParam<std::string> {};

TEST_P(ContactReference, SphereDropMatchesFreeFallAndRest) {
  const validation::Outcome o = validation::findCase("contact_sphere_drop").run(GetParam());
  ASSERT_EQ(o.checks.size(), 10u);  // five measures for each of the two balls
  for (const validation::Check& c : o.checks)
    EXPECT_TRUE(c.passed()) << c.quantity << ": expected " << c.expected << ", got "
                            << c.measured << ", tolerance " << c.tolerance;
}

TEST_P(ContactReference, EveryBodyOfTheContactScenesLandsAndComesToRest) {
  for (const AgreementScene& s : validation::agreementScenes()) {
    const auto bodies = validation::measureContacts(
        std::string(GALE_SOURCE_DIR) + "/scenes/" + s.name + ".scene", GetParam(), s.dt,
        s.duration);
    for (const validation::ContactAggregate& a : bodies) {
      EXPECT_TRUE(a.touched) << s.name << ": " << a.body;
      EXPECT_LT(a.restSpeed, 1e-3) << s.name << ": " << a.body;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, ContactReference, ::testing::ValuesIn(availableBackends()),
                         [](const auto& param) { return param.param; });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(ContactReference);

}  // namespace
}  // namespace gale
