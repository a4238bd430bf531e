#pragma once
/// \file
/// The wind field, sampled at each centre of force: a steady mean wind with an optional vertical
/// shear profile, discrete 1-cosine gusts and Dryden turbulence (docs/aerodynamics.md, "Wind").

#include <cstdint>
#include <optional>
#include <vector>

#include "gale/core/math.h"

namespace gale {

/// How the mean wind grows with height above the ground. Heights are measured along the wind's up
/// direction (Wind::up(): against gravity, +Z unless the world says otherwise).
struct WindShear {
  enum class Profile {
    Uniform,   ///< The same wind at every height.
    PowerLaw,  ///< V(z) = V_ref ((z - z_g) / h_ref)^exponent.
    Log,       ///< V(z) = V_ref ln((z - z_g) / z0) / ln(h_ref / z0).
  };
  Profile profile = Profile::Uniform;
  double referenceHeight = 10.0;  ///< h_ref (m above groundHeight) where the wind is `velocity`.
  double exponent = 1.0 / 7.0;    ///< Power-law exponent (dimensionless, >= 0).
  double roughness = 0.03;        ///< Log-profile roughness length z0 (m, > 0).
  double groundHeight = 0.0;      ///< z_g (m along up): height where the profile starts from zero.

  /// Factor (dimensionless, >= 0) by which the reference wind is scaled at height z (m along up).
  double factor(double z) const;
};

/// A discrete 1-cosine gust, spatially uniform:
/// V_gust(t) = amplitude (1 - cos(2 pi (t - start) / duration)) / 2 for start <= t <= start + duration.
struct Gust {
  double start = 0.0;              ///< s.
  double duration = 1.0;           ///< s, > 0.
  Vec3 amplitude = Vec3::Zero();   ///< Peak gust velocity, world (m/s).

  /// Gust velocity (m/s, world) at time t (s).
  Vec3 at(double t) const;
};

/// Dryden turbulence settings (see docs/aerodynamics.md).
struct TurbulenceSettings {
  double intensity = 1.0;     ///< sigma, standard deviation of each component (m/s), > 0.
  double lengthScale = 50.0;  ///< L, turbulence length scale (m), > 0.
  /// Speed (m/s, > 0) at which the frozen turbulence field is carried past a fixed point; empty:
  /// the mean wind speed at the reference height, at least 1 m/s.
  std::optional<double> convectionSpeed;
  std::uint64_t seed = 1;     ///< Seed of the random series; equal seeds give equal wind.
};

/// Dryden turbulence as a frozen field carried along the mean wind (Taylor's hypothesis): the
/// velocity at point p and time t is the series value at tau = t - (p . d) / U, with d the mean
/// wind direction. The series is generated on a fixed grid of tau (so it does not depend on the
/// simulation step) and interpolated linearly.
///
/// Bounded memory at any tau: the series is made of chunks of chunkLength() grid points, each an
/// independent stationary run of the shaping filters that starts from a state drawn from the
/// chunk's own counter-based noise, so any chunk is generated without the ones before it. The
/// last blendLength() points of a chunk overlap the next chunk and cross-fade into it with
/// weights cos and sin of a quarter-turn ramp, which keeps the variance of independent runs
/// (docs/aerodynamics.md, "Wind"). A few chunks are cached, all allocated on construction: no
/// allocation while sampling, memory fixed whatever the distance or time. Values depend only on
/// (settings, tau), not on the order of sampling. Copies carry their own cache; one object must
/// not be sampled from two threads at once.
class DrydenTurbulence {
 public:
  /// `meanDirection`: unit direction of the mean wind, the longitudinal axis u; the lateral axis
  /// v = up x u is horizontal and w = u x v. `speed`: convection speed U (m/s, > 0). `up`: the
  /// world's unit up direction.
  DrydenTurbulence(const TurbulenceSettings& settings, const Vec3& meanDirection, double speed,
                   const Vec3& up = Vec3::UnitZ());

  /// Turbulent velocity (m/s, world) at point p (m) and time t (s). NaN components when p or t
  /// is not finite (so the fault surfaces where it is checked, never as a plausible wind).
  Vec3 at(const Vec3& p, double t) const;

  /// Components (u, v, w) in m/s along the turbulence axes at series time tau (s); NaN for a
  /// non-finite tau.
  Vec3 components(double tau) const;

  double gridStep() const { return h_; }          ///< Spacing of the generated series (s).
  double convectionSpeed() const { return speed_; }  ///< U (m/s).
  const TurbulenceSettings& settings() const { return settings_; }
  /// Grid points per chunk: sixteen blend lengths, at least 4096.
  std::int64_t chunkLength() const { return chunk_; }
  /// Grid points over which one chunk cross-fades into the next (about 4 correlation times).
  std::int64_t blendLength() const { return blend_; }

 private:
  using State = Eigen::Matrix<double, 5, 1>;  // u (1 state), v (2 states), w (2 states)
  struct Chunk {
    std::int64_t index = 0;
    bool valid = false;
    std::uint64_t lastUse = 0;
    std::vector<Vec3> values;  // chunk_ + blend_ points from tau = index * chunk_ * h
  };
  Vec3 output(const State& x) const;
  const Chunk& chunk(std::int64_t index) const;
  Vec3 point(std::int64_t index, std::int64_t i) const;  // grid point i (0 <= i < chunk_)

  TurbulenceSettings settings_;
  Mat3 axes_;  // columns u, v, w
  double speed_, lambda_, h_;
  std::int64_t chunk_ = 0, blend_ = 0;
  // Exact discretisation of the shaping filters.
  double a_;                      // u: x_{k+1} = a x_k + sqrt(1 - a^2) n
  Eigen::Matrix2d phi_;           // v, w: X_{k+1} = Phi X_k + L n
  Eigen::Matrix2d noise_;
  Eigen::Vector2d stationarySd_;  // standard deviations of the transverse filter states
  Eigen::RowVector2d c_;          // output row, scaled to variance sigma^2
  mutable std::vector<Chunk> cache_;
  mutable std::uint64_t clock_ = 0;
};

/// Fluid velocity field.
struct Wind {
  Vec3 velocity = Vec3::Zero();  ///< Mean wind at the reference height (or everywhere), world (m/s).
  WindShear shear;
  std::vector<Gust> gusts;
  std::optional<TurbulenceSettings> turbulence;

  /// Fluid velocity (m/s, world) at world point p (m) and time t (s).
  Vec3 at(const Vec3& p, double t) const;

  /// True when the wind is the same everywhere at all times (no shear, gusts or turbulence).
  bool isUniform() const {
    return shear.profile == WindShear::Profile::Uniform && gusts.empty() && !turbulence;
  }

  /// Builds the turbulence generator from `turbulence` for the unit up direction `up` (height of
  /// the shear profile, turbulence axes); call after changing the settings (the loader does, and
  /// AeroWorld::setWind does for its world's up). Without settings, removes the generator.
  void prepare(const Vec3& up = Vec3::UnitZ());

  /// The up direction the wind was prepared for (unit).
  const Vec3& up() const { return up_; }

 private:
  std::optional<DrydenTurbulence> dryden_;
  Vec3 up_ = Vec3::UnitZ();
};

}  // namespace gale
