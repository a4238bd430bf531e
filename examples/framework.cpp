// gale as the framework: a scene file, a backend chosen by name and a gale::Simulation stepped in
// a game loop that changes the run as it goes: at 1.2 s it throws a projectile, at 1.5 s the
// wind turns, at 1.8 s the projectile is removed again. Writes the trajectory of every live body
// at every step as CSV (the columns of `gale run --csv`) to standard output and, given a PNG
// path, renders the projectile in flight at 1.3 s off-screen (gale::render).
//
//   framework SCENE [BACKEND [PNG]] > framework.csv   (BACKEND: ode, bullet, ...; default ode)
//
// Up to the wind change the scene's own bodies follow `gale run SCENE --backend BACKEND` exactly
// (the projectile touches nothing), which scripts/examples checks.

#include <cstdint>
#include <cstdio>
#include <exception>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "gale/backends/registry.h"
#include "gale/core/shape.h"
#include "gale/core/simulation.h"
#include "gale/loaders/scene_loader.h"
#include "gale/render/renderer.h"
#include "trajectory_csv.h"

namespace {

constexpr double kDt = 1.0 / 60.0;  // s, one frame and one simulation step
constexpr int kSteps = 120;         // 2 s
constexpr int kThrowStep = 72;      // after 1.2 s
constexpr int kWindStep = 90;       // after 1.5 s
constexpr int kRemoveStep = 108;    // after 1.8 s
constexpr int kPictureStep = 78;    // after 1.3 s

// A spinning 60 g ball thrown well away from the scene's bodies: drag and Magnus lift.
gale::BodySpec projectile() {
  gale::BodySpec b;
  b.name = "Projectile";
  b.shape.type = gale::ShapeType::Sphere;
  b.shape.radius = 0.035;                          // m
  b.mass = 0.06;                                   // kg
  b.inertia = gale::shapeCentroidalInertia(b.shape, b.mass);
  b.position = gale::Vec3(-20.0, -20.0, 1.0);      // m, far from the scene's bodies
  b.linearVelocity = gale::Vec3(15.0, 2.0, 9.0);   // m/s
  b.angularVelocity = gale::Vec3(0.0, 0.0, 60.0);  // rad/s
  b.aero.kind = gale::AeroKind::Sphere;
  return b;
}

// states() has one entry per body slot; a removed body's slot holds no live body.
void writeLiveBodies(gale::Simulation& sim) {
  const auto states = sim.states();
  for (std::uint32_t i = 0; i < states.size(); ++i) {
    if (!sim.backend().bodyId(i).valid()) continue;
    const gale::BodyState& s = states[i];
    examples::writeTrajectoryRow(stdout, sim.time(), sim.scene().bodies[i].name.c_str(), s.com,
                                 s.orientation, s.linearVelocity, s.angularVelocity);
  }
}

// One frame as a picture. states() keeps an entry for a removed body's slot: a non-finite
// position tells the renderer not to draw it.
// The camera follows `body` from 1.5 m behind and to the side.
void writePicture(const gale::Simulation& sim, gale::Backend& backend, gale::BodyId body,
                  const std::string& path) {
  std::vector<gale::BodyState> shown(sim.states().begin(), sim.states().end());
  for (std::uint32_t i = 0; i < shown.size(); ++i)
    if (!backend.bodyId(i).valid())
      shown[i].position = gale::Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  const auto renderer = gale::render::createOffscreenRenderer(640, 360);
  gale::render::Camera camera;
  camera.target = shown[body.index].com;
  camera.eye = camera.target + gale::Vec3(-0.8, -1.2, 0.4);  // m
  camera.fovYDegrees = 30.0;
  gale::render::writePng(renderer->render(sim.scene(), shown, camera), path);
}

int run(const std::string& scenePath, const std::string& backendName, const std::string& png) {
  gale::LoadedScene loaded = gale::loadSceneFile(scenePath);
  for (const gale::SceneDiagnostic& w : loaded.warnings)
    std::fprintf(stderr, "framework: warning: %s\n", w.str().c_str());
  std::unique_ptr<gale::Backend> backend = gale::createBackend(backendName);
  gale::Simulation sim(std::move(loaded.scene), *backend);

  examples::writeTrajectoryHeader(stdout);
  writeLiveBodies(sim);
  gale::BodyId thrown;
  for (int step = 1; step <= kSteps; ++step) {
    sim.step(kDt);
    if (step == kThrowStep) thrown = sim.addBody(projectile());
    if (step == kWindStep) {
      gale::Wind wind = sim.scene().world.wind;
      wind.velocity = gale::Vec3(-6.0, 3.0, 0.0);  // m/s: the wind turns and freshens
      sim.setWind(wind);
    }
    if (step == kRemoveStep) sim.removeBody(thrown);
    if (step == kPictureStep && !png.empty()) writePicture(sim, *backend, thrown, png);
    writeLiveBodies(sim);
  }
  std::fprintf(stderr, "framework: %llu steps on %s, %g s simulated\n",
               static_cast<unsigned long long>(sim.stepCount()), backendName.c_str(), sim.time());
  return std::fflush(stdout) == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 4) {
    std::fprintf(stderr, "usage: %s SCENE [BACKEND [PNG]]\n", argv[0]);
    return 2;
  }
  try {
    return run(argv[1], argc >= 3 ? argv[2] : "ode", argc == 4 ? argv[3] : "");
  } catch (const std::exception& e) {  // scene errors (file:line: message), unknown backends, ...
    std::fprintf(stderr, "framework: %s\n", e.what());
    return 1;
  }
}
