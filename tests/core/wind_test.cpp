// Wind field: shear profiles and gusts by hand, Dryden turbulence statistics against its
// spectrum, determinism; ISA air against the standard-atmosphere table.

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "gale/core/fluid.h"
#include "gale/core/wind.h"

namespace gale {
namespace {

TEST(WindShear, PowerLawAndLogProfilesByHand) {
  Wind w;
  w.velocity = Vec3(10, 0, 0);
  w.shear.profile = WindShear::Profile::PowerLaw;
  w.shear.referenceHeight = 10.0;
  EXPECT_NEAR(w.at(Vec3(0, 0, 25), 0).x(), 10.0 * 1.13985228105, 1e-9);  // (25/10)^(1/7)
  EXPECT_NEAR(w.at(Vec3(0, 0, 10), 0).x(), 10.0, 1e-12);
  EXPECT_EQ(w.at(Vec3(0, 0, -1), 0).x(), 0.0);  // below the ground: no wind
  w.shear.profile = WindShear::Profile::Log;
  w.shear.roughness = 0.03;
  EXPECT_NEAR(w.at(Vec3(0, 0, 25), 0).x(), 10.0 * 1.15773251466, 1e-9);  // ln(25/z0)/ln(10/z0)
  EXPECT_EQ(w.at(Vec3(0, 0, 0.01), 0).x(), 0.0);
  w.shear.groundHeight = 5.0;  // the profile starts at the ground
  EXPECT_NEAR(w.at(Vec3(0, 0, 15), 0).x(), 10.0, 1e-12);
}

TEST(Gust, OneMinusCosineShape) {
  Gust g{2.0, 4.0, Vec3(0, 6, 0)};
  EXPECT_EQ(g.at(1.9), Vec3::Zero());
  EXPECT_NEAR(g.at(4.0).y(), 6.0, 1e-12);   // peak at mid-gust
  EXPECT_NEAR(g.at(3.0).y(), 3.0, 1e-12);   // half at a quarter
  EXPECT_NEAR(g.at(6.0).y(), 0.0, 1e-12);
  EXPECT_EQ(g.at(6.1), Vec3::Zero());
  Wind w;
  w.velocity = Vec3(1, 0, 0);
  w.gusts.push_back(g);
  EXPECT_NEAR(w.at(Vec3::Zero(), 4.0).y(), 6.0, 1e-12);
  EXPECT_NEAR(w.at(Vec3::Zero(), 4.0).x(), 1.0, 1e-12);
}

// Sample statistics of the turbulence series at a fixed point.
struct Stats {
  Vec3 mean = Vec3::Zero(), variance = Vec3::Zero();
  Vec3 correlationAtScale = Vec3::Zero();  // autocorrelation at lag L / U, normalised
};

Stats measure(const DrydenTurbulence& d, double duration) {
  const double h = d.gridStep();
  const double lag = d.settings().lengthScale / d.convectionSpeed();
  const int lagSteps = static_cast<int>(std::lround(lag / h));
  std::vector<Vec3> x;
  for (double t = 0; t < duration; t += h) x.push_back(d.components(t));
  Stats s;
  for (const Vec3& v : x) s.mean += v;
  s.mean /= double(x.size());
  Vec3 cov = Vec3::Zero();
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Vec3 a = x[i] - s.mean;
    s.variance += a.cwiseProduct(a);
    if (i + lagSteps < x.size()) cov += a.cwiseProduct(x[i + lagSteps] - s.mean);
  }
  s.variance /= double(x.size());
  cov /= double(x.size() - lagSteps);
  s.correlationAtScale = cov.cwiseQuotient(s.variance);
  return s;
}

TEST(DrydenTurbulence, StatisticsMatchTheSpectrum) {
  // sigma = 2 m/s, L = 20 m, U = 10 m/s: correlation time 2 s; 40 000 s is 20 000 of them, so
  // the sample mean is within ~3 sigma/sqrt(10 000) and the variance within a few percent.
  TurbulenceSettings t;
  t.intensity = 2.0;
  t.lengthScale = 20.0;
  t.seed = 7;
  const DrydenTurbulence d(t, Vec3::UnitX(), 10.0);
  const Stats s = measure(d, 40000.0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(s.mean[i], 0.0, 0.06) << i;
    EXPECT_NEAR(s.variance[i], 4.0, 0.25) << i;
  }
  // Dryden correlations at lag L/U: longitudinal exp(-1) = 0.368; transverse
  // (1 - 1/2) exp(-1) = 0.184.
  EXPECT_NEAR(s.correlationAtScale[0], std::exp(-1.0), 0.03);
  EXPECT_NEAR(s.correlationAtScale[1], 0.5 * std::exp(-1.0), 0.03);
  EXPECT_NEAR(s.correlationAtScale[2], 0.5 * std::exp(-1.0), 0.03);
}

TEST(DrydenTurbulence, DeterministicAndIndependentOfSamplingOrder) {
  TurbulenceSettings t;
  t.seed = 42;
  const DrydenTurbulence a(t, Vec3(1, 1, 0), 5.0), b(t, Vec3(1, 1, 0), 5.0);
  // a is sampled forward, b backward and at negative times first: same values.
  std::vector<Vec3> fa, fb(200);
  for (int i = 0; i < 200; ++i) fa.push_back(a.at(Vec3(3, -2, 1), 0.37 * i - 20.0));
  for (int i = 199; i >= 0; --i) fb[i] = b.at(Vec3(3, -2, 1), 0.37 * i - 20.0);
  for (int i = 0; i < 200; ++i) EXPECT_EQ(fa[i], fb[i]) << i;
  t.seed = 43;
  const DrydenTurbulence c(t, Vec3(1, 1, 0), 5.0);
  EXPECT_NE(c.at(Vec3::Zero(), 10.0), a.at(Vec3::Zero(), 10.0));
}

TEST(DrydenTurbulence, FrozenFieldIsCarriedByTheMeanWind) {
  // The gust felt at x = 0 at time t is felt at x = U dt downstream at t + dt.
  TurbulenceSettings t;
  const DrydenTurbulence d(t, Vec3::UnitX(), 8.0);
  for (double time : {0.3, 5.0, 12.7})
    EXPECT_LT((d.at(Vec3(16, 0, 0), time + 2.0) - d.at(Vec3::Zero(), time)).norm(), 1e-12);
}

TEST(DrydenTurbulence, ChunkSeamsAreSmooth) {
  // The series is made of independent chunks cross-faded into each other. Where a fade starts
  // and where it ends, the grid-to-grid increments must look like the increments anywhere else:
  // a plain cut from one chunk to the next would be a jump of variance 2 sigma^2 there, an order
  // of magnitude above the usual increment (300 seams, 600 increments: RMS known within ~5 %).
  TurbulenceSettings t;
  t.intensity = 1.5;
  t.lengthScale = 20.0;
  const DrydenTurbulence d(t, Vec3::UnitX(), 10.0);
  const double h = d.gridStep();
  const std::int64_t m = d.chunkLength(), b = d.blendLength();
  ASSERT_GT(b, 0);
  ASSERT_GE(m, 16 * b);
  Vec3 seam = Vec3::Zero(), interior = Vec3::Zero();
  double nSeam = 0, nInterior = 0;
  for (std::int64_t k = -150 * m; k < 150 * m; ++k) {
    const Vec3 step = d.components(double(k + 1) * h) - d.components(double(k) * h);
    const std::int64_t next = (((k + 1) % m) + m) % m;  // k + 1's position within its chunk
    if (next == 0 || next == b) {
      seam += step.cwiseProduct(step);
      ++nSeam;
    } else {
      interior += step.cwiseProduct(step);
      ++nInterior;
    }
  }
  for (int c = 0; c < 3; ++c) {
    const double ratio = std::sqrt((seam[c] / nSeam) / (interior[c] / nInterior));
    EXPECT_GT(ratio, 0.8) << c;
    EXPECT_LT(ratio, 1.25) << c;
  }
}

TEST(DrydenTurbulence, FarAwayPointsAreFiniteAndReproducible) {
  // Memory does not grow with distance or time: a body 1e9 m downwind, or a time of 1e12 s,
  // costs one chunk like any other; values stay the same after the cache has been churned.
  TurbulenceSettings t;
  t.seed = 3;
  const DrydenTurbulence d(t, Vec3::UnitX(), 7.0);
  const Vec3 near = d.at(Vec3(1, 2, 3), 4.0);
  for (double x : {1e6, -1e9, 1e15, 1e300, -1e300}) {
    EXPECT_TRUE(d.at(Vec3(x, 0, 0), 0.0).allFinite()) << x;
    EXPECT_TRUE(d.at(Vec3::Zero(), x).allFinite()) << x;
  }
  EXPECT_EQ(d.at(Vec3(1, 2, 3), 4.0), near);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(d.at(Vec3(nan, 0, 0), 0.0).allFinite());
  EXPECT_FALSE(d.at(Vec3::Zero(), std::numeric_limits<double>::infinity()).allFinite());
}

TEST(Wind, TurbulenceIsAddedOnlyWhenPrepared) {
  Wind w;
  w.velocity = Vec3(5, 0, 0);
  w.turbulence = TurbulenceSettings{};
  EXPECT_EQ(w.at(Vec3::Zero(), 3.0), Vec3(5, 0, 0));
  w.prepare();
  EXPECT_NE(w.at(Vec3::Zero(), 3.0), Vec3(5, 0, 0));
  EXPECT_FALSE(w.isUniform());
}

TEST(StandardAtmosphere, MatchesTheTable) {
  // U.S. Standard Atmosphere 1976 / ISA density at geometric altitude (kg/m^3).
  EXPECT_NEAR(Fluid::standardAtmosphere(0).density, 1.2250, 1e-4);
  EXPECT_NEAR(Fluid::standardAtmosphere(1000).density, 1.1117, 1e-4);
  EXPECT_NEAR(Fluid::standardAtmosphere(5000).density, 0.73643, 1e-4);
  EXPECT_NEAR(Fluid::standardAtmosphere(11000).density, 0.36480, 1e-4);
  EXPECT_NEAR(Fluid::standardAtmosphere(15000).density, 0.19476, 1e-4);
  EXPECT_NEAR(Fluid::standardAtmosphere(0).viscosity, 1.7894e-5, 1e-8);
  EXPECT_THROW(Fluid::standardAtmosphere(25000), std::invalid_argument);
}

}  // namespace
}  // namespace gale
