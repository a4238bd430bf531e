// Sampling the wind allocates nothing: the turbulence's chunk cache is allocated when it is
// made, the grid and the local fields are plain data. Counted with the replacement
// global operator new of tests/support/allocation_counter.cpp (this file is its own test program
// so the replacement affects nothing else).

#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "allocation_counter.h"
#include "gale/core/wind.h"

namespace gale {
namespace {

// Samples `w` at 20 000 points spread over 2 km and 2000 s (new chunks and time slices all the
// way) and returns the allocations made meanwhile.
long allocationsWhileSampling(const Wind& w) {
  Vec3 sum = Vec3::Zero();
  testing::startCountingAllocations();
  for (int k = 0; k < 20000; ++k) {
    const double t = 0.1 * k;
    sum += w.at(Vec3(0.1 * k - 1000.0, 0.37 * (k % 50), 2.0 + (k % 7)), t);
  }
  const long counted = testing::stopCountingAllocations();
  EXPECT_TRUE(sum.allFinite());
  return counted;
}

TEST(NoAllocationPerSample, IsotropicAndMilTurbulence) {
  Wind w;
  w.velocity = Vec3(6, 1, 0);
  w.shear.profile = WindShear::Profile::PowerLaw;
  w.turbulence = TurbulenceSettings{};
  w.turbulence->lengthScale = 5.0;
  w.turbulence->intensity = 1.5;
  w.prepare();
  EXPECT_EQ(allocationsWhileSampling(w), 0);
  TurbulenceSettings mil;
  mil.scales = TurbulenceSettings::Scales::MilF8785C;
  mil.height = 20.0;
  w.turbulence = mil;
  w.prepare();
  EXPECT_EQ(allocationsWhileSampling(w), 0);
}

TEST(NoAllocationPerSample, GridAndLocalFields) {
  Wind w;
  auto grid = std::make_shared<WindGrid>();
  grid->counts = {3, 2, 2};
  grid->times = {0.0, 100.0};
  grid->spacing = Vec3(100, 100, 5);
  grid->values.assign(24, Vec3(1, 2, 0));
  w.grid = grid;
  w.vortices.push_back(LambOseenVortex{});
  w.thermals.push_back(Thermal{});
  w.downwashes.push_back(Downwash{});
  w.prepare();
  EXPECT_EQ(allocationsWhileSampling(w), 0);
}

TEST(NoAllocationPerSample, CountingWorks) {
  testing::startCountingAllocations();
  auto* p = new std::vector<int>(100);
  const long counted = testing::stopCountingAllocations();
  delete p;
  EXPECT_GE(counted, 1);
}

}  // namespace
}  // namespace gale
