#pragma once
// The world of the ode_world and bullet_world examples, as a game would hold it: plain numbers.
// scenes/ball_and_card.scene describes the same world for `gale run` (keep the two in step).

#include "gale/core/aero_world.h"
#include "gale/core/math.h"
#include "gale/core/wind.h"

namespace examples {

inline const gale::Vec3 kGravity(0.0, 0.0, -9.81);  // m/s^2
inline const gale::Vec3 kWind(2.0, 1.0, 0.0);       // m/s, steady and uniform
constexpr double kDuration = 2.0;                   // s of simulated time

/// The wind gale's aerodynamics blows: kWind everywhere, at all times.
inline gale::Wind wind() {
  gale::Wind w;
  w.velocity = kWind;
  return w;
}

/// A thrown ball with backspin and side spin: Magnus lift up and sideways.
struct Ball {
  static constexpr const char* kName = "Ball";
  static constexpr double kRadius = 0.0366;  // m
  static constexpr double kMass = 0.145;     // kg
  inline static const gale::Vec3 kCentre{0.0, 0.0, 1.8};       // m, world (centre = COM)
  inline static const gale::Vec3 kVelocity{24.0, 0.0, 7.0};    // m/s
  inline static const gale::Vec3 kSpin{0.0, -145.0, 38.0};     // rad/s, 0.63 rad per 1/240 s

  /// Its aerodynamics: sphere drag and Magnus lift, centred on the COM.
  static gale::SphereAero aero() {
    gale::SphereAero sphere;
    sphere.params.radius = kRadius;
    return sphere;
  }
};

/// A playing card released tilted: it flutters as it falls.
struct Card {
  static constexpr const char* kName = "Card";
  inline static const gale::Vec3 kSize{0.089, 0.064, 0.0003};  // m, along its x, y, z
  static constexpr double kMass = 0.0018;                       // kg
  // 20 degrees about +y, (w, x, y, z).
  inline static const gale::Quat kOrientation{0.98480775301220802, 0.0, 0.17364817766693033, 0.0};
  inline static const gale::Vec3 kBaseCentre{0.0, 5.0, 3.0};    // m, world (the scene's Position)
  inline static const gale::Vec3 kSpin{0.0, 0.5, 0.2};          // rad/s

  /// The card's centre, its COM (m, world): half its thickness above the centre of its base.
  static gale::Vec3 centre() {
    return kBaseCentre + kOrientation * gale::Vec3(0.0, 0.0, 0.5 * kSize.z());
  }

  /// Its aerodynamics: a flat plate with its normal along the card's z, spanning its x (size a)
  /// and y (size b), centred on the COM.
  static gale::PlateAero aero() {
    gale::PlateAero plate;
    plate.params.sizeA = kSize.x();
    plate.params.sizeB = kSize.y();
    return plate;
  }
};

}  // namespace examples
