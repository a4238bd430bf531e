#include "world_blocks.h"

#include <cmath>

namespace gale::loaders::detail {

const std::vector<std::string_view>& worldKeys() {
  static const std::vector<std::string_view> kKeys = {
      "Gravity", "Fluid", "FluidDensity", "FluidViscosity", "Altitude", "DragLaw", "Wind",
      "WindProfile", "WindReferenceHeight", "WindExponent", "WindRoughness",
      "TurbulenceIntensity", "TurbulenceLength", "TurbulenceSpeed", "TurbulenceSeed", "Ground",
      "GroundHeight", "GroundFriction", "GroundRestitution"};
  return kKeys;
}

const std::vector<std::string_view>& gustKeys() {
  static const std::vector<std::string_view> kKeys = {"Start", "Duration", "Amplitude"};
  return kKeys;
}

const std::vector<std::string_view>& cameraKeys() {
  static const std::vector<std::string_view> kKeys = {"Eye", "Target", "FieldOfView"};
  return kKeys;
}

namespace {

void buildFluid(Values& v, const Block& b, WorldSpec& w) {
  const auto fluid = v.choice(b, "Fluid", {"Air", "Water", "Custom", "ISA"});
  const bool custom = fluid == 2u, isa = fluid == 3u;
  if (fluid == 0u) w.fluid = Fluid::air();
  if (fluid == 1u) w.fluid = Fluid::water();
  v.requireContext(b, {"FluidDensity", "FluidViscosity"}, custom, "'Fluid: Custom'");
  v.requireContext(b, {"Altitude"}, isa, "'Fluid: ISA'");
  if (custom) {
    const auto rho = v.positive(b, "FluidDensity"), mu = v.positive(b, "FluidViscosity");
    if (rho) w.fluid.density = *rho;
    if (mu) w.fluid.viscosity = *mu;
  }
  if (isa) {
    const double altitude = v.getNumber(b, "Altitude").value_or(0.0);
    if (altitude < -500.0 || altitude > 20000.0)
      v.error(Values::entry(b, "Altitude")->line, "World Altitude: must be in [-500, 20000] m");
    else
      w.fluid = Fluid::standardAtmosphere(altitude);
  }
}

void buildGround(Values& v, const Block& b, WorldSpec& w) {
  const std::optional<bool> ground = v.getFlag(b, "Ground");
  v.requireContext(b, {"GroundHeight", "GroundFriction", "GroundRestitution"},
                   ground.value_or(false), "'Ground: true'");
  if (!ground.value_or(false)) return;
  GroundDesc g;
  if (auto h = v.getNumber(b, "GroundHeight")) g.height = *h;
  if (auto mu = v.nonNegative(b, "GroundFriction")) g.friction = *mu;
  if (auto r = v.nonNegative(b, "GroundRestitution")) {
    const Entry* e = Values::entry(b, "GroundRestitution");
    if (*r > 1.0) v.error(e->line, "World GroundRestitution: must be in [0, 1], got " + shown(e->value));
    g.restitution = *r;
  }
  w.ground = g;
}

// The mean wind's shear profile (after the ground, whose height it starts from).
void buildShear(Values& v, const Block& b, WorldSpec& w) {
  WindShear& shear = w.wind.shear;
  shear.groundHeight = w.ground ? w.ground->height : 0.0;
  const auto profile = v.choice(b, "WindProfile", {"Uniform", "PowerLaw", "Log"});
  if (profile == 1u) shear.profile = WindShear::Profile::PowerLaw;
  if (profile == 2u) shear.profile = WindShear::Profile::Log;
  const bool sheared = profile.value_or(0) != 0;
  v.requireContext(b, {"WindReferenceHeight"}, sheared, "'WindProfile: PowerLaw' or 'Log'");
  v.requireContext(b, {"WindExponent"}, profile == 1u, "'WindProfile: PowerLaw'");
  v.requireContext(b, {"WindRoughness"}, profile == 2u, "'WindProfile: Log'");
  if (auto h = v.positive(b, "WindReferenceHeight", false)) shear.referenceHeight = *h;
  if (auto x = v.nonNegative(b, "WindExponent")) shear.exponent = *x;
  if (auto z0 = v.positive(b, "WindRoughness", false)) shear.roughness = *z0;
  if (profile == 2u && shear.roughness >= shear.referenceHeight)
    v.error(b.line, "World: WindRoughness must be below WindReferenceHeight");
}

void buildTurbulence(Values& v, const Block& b, WorldSpec& w) {
  const bool turbulent = Values::entry(b, "TurbulenceIntensity") != nullptr;
  v.requireContext(b, {"TurbulenceLength", "TurbulenceSpeed", "TurbulenceSeed"}, turbulent,
                   "'TurbulenceIntensity'");
  if (!turbulent) return;
  TurbulenceSettings t;
  if (auto sigma = v.positive(b, "TurbulenceIntensity")) t.intensity = *sigma;
  if (auto l = v.positive(b, "TurbulenceLength", false)) t.lengthScale = *l;
  if (auto u = v.positive(b, "TurbulenceSpeed", false)) t.convectionSpeed = *u;
  if (auto seed = v.seed(b, "TurbulenceSeed")) t.seed = *seed;
  w.wind.turbulence = t;
}

}  // namespace

void buildWorld(SceneBuild& build, const Block& b) {
  Values& v = build.values;
  WorldSpec& w = build.scene.world;
  if (auto g = v.getVec3(b, "Gravity")) w.gravity = *g;
  buildFluid(v, b, w);
  if (const auto law = v.dragLaw(b)) w.dragLaw = *law;
  buildGround(v, b, w);
  if (auto wind = v.getVec3(b, "Wind")) w.wind.velocity = *wind;
  buildShear(v, b, w);
  buildTurbulence(v, b, w);
}

void buildGust(SceneBuild& build, const Block& b) {
  Values& v = build.values;
  Gust g;
  if (auto a = v.requiredVec3(b, "Amplitude")) g.amplitude = *a;
  if (auto t0 = v.getNumber(b, "Start")) g.start = *t0;
  if (auto d = v.positive(b, "Duration", false)) g.duration = *d;
  build.scene.world.wind.gusts.push_back(g);
}

void buildCamera(SceneBuild& build, const Block& b) {
  Values& v = build.values;
  CameraSpec camera;
  const Entry* eye = v.required(b, "Eye");
  const Entry* target = v.required(b, "Target");
  const auto e = eye ? v.vec3(b, "Eye", *eye) : std::nullopt;
  const auto t = target ? v.vec3(b, "Target", *target) : std::nullopt;
  if (auto fov = v.positive(b, "FieldOfView", false)) {
    if (*fov >= 180.0)
      v.error(Values::entry(b, "FieldOfView")->line, "Camera FieldOfView: must be in (0, 180) degrees");
    camera.fovYDegrees = *fov;
  }
  if (!e || !t) return;
  if ((*e - *t).norm() < 1e-9) {
    v.error(b.line, "Camera: Eye and Target must differ");
    return;
  }
  if (!std::isfinite((*e - *t).norm())) {
    v.error(b.line, "Camera: Eye and Target are too far apart");
    return;
  }
  camera.eye = *e;
  camera.target = *t;
  build.scene.camera = camera;
}

}  // namespace gale::loaders::detail
