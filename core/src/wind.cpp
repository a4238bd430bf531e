#include "gale/core/wind.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <Eigen/Cholesky>

namespace gale {

double WindShear::factor(double z) const {
  const double height = z - groundHeight;
  switch (profile) {
    case Profile::Uniform:
      return 1.0;
    case Profile::PowerLaw:
      return height > 0.0 ? std::pow(height / referenceHeight, exponent) : 0.0;
    case Profile::Log:
      return height > roughness ? std::log(height / roughness) / std::log(referenceHeight / roughness)
                                : 0.0;
  }
  return 1.0;
}

Vec3 Gust::at(double t) const {
  if (t < start || t > start + duration) return Vec3::Zero();
  return amplitude * (0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * (t - start) / duration)));
}

namespace {

// Counter-based generator: a standard normal variate that depends only on (seed, stream, k).
std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

double normal(std::uint64_t seed, std::uint64_t stream, std::int64_t k) {
  const std::uint64_t base = splitmix(seed ^ splitmix(stream * 0x100000001b3ull ^
                                                      static_cast<std::uint64_t>(k)));
  const double u1 = (static_cast<double>(base >> 11) + 0.5) * 0x1.0p-53;
  const double u2 = (static_cast<double>(splitmix(base) >> 11) + 0.5) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

// `preferred` with its part along the unit `up` removed, normalised; the next world axis when
// `preferred` is along `up`.
Vec3 horizontal(const Vec3& up, const Vec3& preferred) {
  const std::array<Vec3, 4> candidates{preferred, Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
  for (const Vec3& axis : candidates) {
    const Vec3 h = axis - axis.dot(up) * up;
    if (h.norm() > 1e-6) return h.normalized();
  }
  return preferred;  // unreachable for a unit `up`
}

}  // namespace

DrydenTurbulence::DrydenTurbulence(const TurbulenceSettings& settings, const Vec3& meanDirection,
                                   double speed, const Vec3& up)
    : settings_(settings), speed_(speed) {
  if (!(settings.intensity > 0.0) || !(settings.lengthScale > 0.0) || !(speed > 0.0) ||
      !std::isfinite(settings.intensity) || !std::isfinite(settings.lengthScale) ||
      !std::isfinite(speed))
    throw std::invalid_argument("turbulence needs a finite intensity, length scale and speed > 0");
  // Axes: u along the mean wind, v horizontal across it, w = u x v (up for a horizontal wind).
  // Without a mean wind u is world x made horizontal; for a vertical mean wind v is world y made
  // horizontal (each exactly x and y in a Z-up world).
  Vec3 u = meanDirection.norm() > 0.0 ? Vec3(meanDirection.normalized())
                                      : horizontal(up, Vec3::UnitX());
  Vec3 v = up.cross(u);
  if (v.norm() < 1e-9) v = horizontal(up, Vec3::UnitY());
  v.normalize();
  axes_.col(0) = u;
  axes_.col(1) = v;
  axes_.col(2) = u.cross(v);

  lambda_ = speed / settings.lengthScale;  // 1/s: inverse correlation time L / U
  h_ = std::min(0.05, 0.1 / lambda_);      // s: at least 10 points per correlation time
  const double lh = lambda_ * h_;
  a_ = std::exp(-lh);
  // Transverse filter (1 + sqrt(3) s/lambda) / (1 + s/lambda)^2 as x1' = x2,
  // x2' = -lambda^2 x1 - 2 lambda x2 + white noise; stationary covariance P = diag(1/(4 l^3), 1/(4 l)).
  phi_ << 1.0 + lh, h_, -lambda_ * lambda_ * h_, 1.0 - lh;
  phi_ *= a_;
  Eigen::Matrix2d p = Eigen::Matrix2d::Zero();
  p(0, 0) = 1.0 / (4.0 * lambda_ * lambda_ * lambda_);
  p(1, 1) = 1.0 / (4.0 * lambda_);
  noise_ = Eigen::Matrix2d(p - phi_ * p * phi_.transpose()).llt().matrixL();
  stationarySd_ = Eigen::Vector2d(std::sqrt(p(0, 0)), std::sqrt(p(1, 1)));
  // Output y = lambda^2 x1 + sqrt(3) lambda x2 has variance lambda; scale it to sigma^2.
  c_ << lambda_ * lambda_, std::sqrt(3.0) * lambda_;
  c_ *= settings.intensity / std::sqrt(lambda_);

  // Cross-fade over about 4 correlation times (40 points when h = 0.1 / lambda; more points when
  // h is capped at 0.05 s for a slow field, at most 4096), and chunks of sixteen of those, so
  // the cross-fades take 1/16 of the series. At most 4 x (65 536 + 4096) points, 6.7 MB.
  blend_ = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::ceil(4.0 / lh)), 40, 4096);
  chunk_ = std::max<std::int64_t>(4096, 16 * blend_);
  cache_.resize(4);
  for (Chunk& c : cache_) c.values.resize(static_cast<std::size_t>(chunk_ + blend_));
}

Vec3 DrydenTurbulence::output(const State& x) const {
  return Vec3(settings_.intensity * x(0), c_.dot(x.segment<2>(1)), c_.dot(x.segment<2>(3)));
}

const DrydenTurbulence::Chunk& DrydenTurbulence::chunk(std::int64_t index) const {
  ++clock_;
  Chunk* slot = &cache_.front();
  for (Chunk& c : cache_) {
    if (c.valid && c.index == index) {
      c.lastUse = clock_;
      return c;
    }
    if (!c.valid || c.lastUse < slot->lastUse) slot = &c;
  }
  // Streams 0-4 drive the filters, 5-9 draw each chunk's stationary start; the counter runs
  // over (chunk, point), so chunks share no noise.
  const std::uint64_t seed = settings_.seed;
  const auto counter = [&](std::int64_t i) {
    return static_cast<std::int64_t>(static_cast<std::uint64_t>(index) *
                                         static_cast<std::uint64_t>(chunk_ + blend_) +
                                     static_cast<std::uint64_t>(i));
  };
  State x;
  x(0) = normal(seed, 5, index);
  for (int c = 0; c < 2; ++c) {
    x(1 + 2 * c) = stationarySd_(0) * normal(seed, 6 + 2 * c, index);
    x(2 + 2 * c) = stationarySd_(1) * normal(seed, 7 + 2 * c, index);
  }
  const double noiseU = std::sqrt(1.0 - a_ * a_);
  for (std::int64_t i = 0; i < chunk_ + blend_; ++i) {
    if (i > 0) {
      const std::int64_t k = counter(i);
      x(0) = a_ * x(0) + noiseU * normal(seed, 0, k);
      for (int c = 0; c < 2; ++c) {
        const Eigen::Vector2d n(normal(seed, 1 + 2 * c, k), normal(seed, 2 + 2 * c, k));
        x.segment<2>(1 + 2 * c) = phi_ * x.segment<2>(1 + 2 * c) + noise_ * n;
      }
    }
    slot->values[static_cast<std::size_t>(i)] = output(x);
  }
  slot->index = index;
  slot->valid = true;
  slot->lastUse = clock_;
  return *slot;
}

Vec3 DrydenTurbulence::point(std::int64_t index, std::int64_t i) const {
  const Vec3 own = chunk(index).values[static_cast<std::size_t>(i)];
  if (i >= blend_) return own;
  // The first blend_ points of a chunk fade in over the tail of the one before it.
  const Vec3 before = chunk(index - 1).values[static_cast<std::size_t>(chunk_ + i)];
  const double theta = 0.5 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(blend_);
  return std::cos(theta) * before + std::sin(theta) * own;
}

Vec3 DrydenTurbulence::components(double tau) const {
  const double s = tau / h_;
  if (!std::isfinite(s)) return Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  const double m = static_cast<double>(chunk_);
  const double chunkIndex = std::floor(s / m);
  double within = s - chunkIndex * m;  // grid position inside the chunk, [0, chunk_)
  within = std::clamp(within, 0.0, m - 1e-9 * m);
  const double f = std::floor(within);
  const double w = within - f;
  // Far-away chunks (|tau| beyond about 1e17 s) wrap around: still finite, still stationary.
  const auto index = static_cast<std::int64_t>(std::fmod(chunkIndex, 0x1p62));
  const auto i = static_cast<std::int64_t>(f);
  const Vec3 lo = point(index, i);
  const Vec3 hi = i + 1 < chunk_ ? point(index, i + 1) : point(index + 1, 0);
  return (1.0 - w) * lo + w * hi;
}

Vec3 DrydenTurbulence::at(const Vec3& p, double t) const {
  const double tau = t - p.dot(axes_.col(0)) / speed_;
  return axes_ * components(tau);
}

Vec3 Wind::at(const Vec3& p, double t) const {
  Vec3 v = velocity;
  if (shear.profile != WindShear::Profile::Uniform) v *= shear.factor(p.dot(up_));
  for (const Gust& g : gusts) v += g.at(t);
  if (dryden_) v += dryden_->at(p, t);
  return v;
}

void Wind::prepare(const Vec3& up) {
  up_ = up;
  dryden_.reset();
  if (!turbulence) return;
  const double mean = velocity.norm();
  const double speed = turbulence->convectionSpeed.value_or(std::max(mean, 1.0));
  dryden_.emplace(*turbulence, velocity, speed, up_);
}

}  // namespace gale
