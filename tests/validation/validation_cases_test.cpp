// Every validation case (cases.h) on every compiled backend, or once for the engine-free ones:
// each check within its stated tolerance. These are the numbers docs/validation.md prints. The
// cases asserted in tests/backends (Case::test) are left to those files.

#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "cases.h"
#include "gale/backends/registry.h"

namespace gale::validation {
namespace {

std::vector<std::tuple<std::string, std::string>> runs() {
  std::vector<std::tuple<std::string, std::string>> out;
  for (const Case& c : allCases()) {
    if (c.test != "tests/validation/validation_cases_test.cpp") continue;  // asserted elsewhere
    if (c.engineFree) {
      out.emplace_back(c.id, "core");
    } else {
      for (const std::string& b : availableBackends()) out.emplace_back(c.id, b);
    }
  }
  return out;
}

class ValidationCase : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(ValidationCase, ChecksAreWithinTolerance) {
  const auto& [id, backend] = GetParam();
  const Case& c = findCase(id);
  const Outcome o = c.run(c.engineFree ? "" : backend);
  ASSERT_FALSE(o.checks.empty());
  for (const Check& k : o.checks)
    EXPECT_TRUE(k.passed()) << k.quantity << ": expected " << k.expected << ", got " << k.measured
                            << " (error " << k.error() << ", tolerance " << k.tolerance << ")";
}

INSTANTIATE_TEST_SUITE_P(All, ValidationCase, ::testing::ValuesIn(runs()),
                         [](const auto& param) {
                           return std::get<0>(param.param) + "_" + std::get<1>(param.param);
                         });

}  // namespace
}  // namespace gale::validation
