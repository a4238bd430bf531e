// `gale compare SCENE --backends ode,bullet ...`: run one scene on several backends in lockstep
// with the same time step and report how far their results drift apart.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "gale/core/atomic_file.h"
#include "gale/core/simulation.h"
#include "gale/loaders/scene_loader.h"
#include "interrupt.h"
#include "gale/backends/registry.h"
#if GALE_HAVE_RENDER
#include "gale/render/canvas.h"
#include "render_options.h"
#endif

namespace gale::cli {
namespace {

struct CompareOptions {
  std::string scene;
  std::string backends = "ode,bullet";
  double dt = 1.0 / 60.0;
  double duration = 5.0;
  std::string png;
  std::string chart;
  std::string chartX = "distance";
  std::string csv;
  double maxDivergence = 1e-3;
  bool maxDivergenceGiven = false;
  int width = 960;
  int height = 540;
};

// Divergence of one body between a backend and the reference (the first backend).
struct Divergence {
  double maxCom = 0.0;    // m
  double finalCom = 0.0;  // m
  double maxAngle = 0.0;  // rad
  std::optional<double> firstOver;  // s
};

double kineticEnergy(const BodySpec& b, const BodyState& s) {
  const Mat3 r = s.orientation.normalized().toRotationMatrix();
  const Mat3 inertia = r * b.inertia * r.transpose();
  return 0.5 * b.mass * s.linearVelocity.squaredNorm() +
         0.5 * s.angularVelocity.dot(inertia * s.angularVelocity);
}

// m g.h relative to z = 0: -m (g . com).
double potentialEnergy(const BodySpec& b, const BodyState& s, const Vec3& gravity) {
  return -b.mass * gravity.dot(s.com);
}

std::string sci(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.3e", v);
  return buffer;
}

std::string fixed(double v, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

std::string pad(const std::string& s, std::size_t width) {
  return s.size() >= width ? s + " " : s + std::string(width - s.size(), ' ');
}

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto a = item.find_first_not_of(' ');
    const auto b = item.find_last_not_of(' ');
    out.push_back(a == std::string::npos ? "" : item.substr(a, b - a + 1));
  }
  return out;
}

#if GALE_HAVE_RENDER
// Distinct, readable line colours (sRGB) for the chart's bodies.
Vec3 paletteColor(std::size_t i) {
  static const Vec3 colors[] = {{0.12, 0.47, 0.71}, {0.84, 0.15, 0.16}, {0.17, 0.63, 0.17},
                                {1.00, 0.50, 0.05}, {0.58, 0.40, 0.74}, {0.55, 0.34, 0.29},
                                {0.89, 0.47, 0.76}, {0.50, 0.50, 0.50}, {0.74, 0.74, 0.13},
                                {0.09, 0.75, 0.81}};
  return colors[i % std::size(colors)];
}

int writePictures(const CompareOptions& o, const std::vector<std::string>& names,
                  const std::vector<std::unique_ptr<Simulation>>& sims,
                  const std::vector<RunHistory>& histories) {
  const Scene& scene = sims[0]->scene();
  const std::string sceneName = std::filesystem::path(o.scene).filename().string();
  try {
    if (!o.png.empty()) {
      std::optional<double> low;
      for (const RunHistory& h : histories)
        if (h.lowest()) low = low ? std::min(*low, *h.lowest()) : *h.lowest();
      std::vector<std::vector<BodyState>> shown;
      for (const RunHistory& h : histories) {
        const auto key = h.keyStates();
        shown.insert(shown.end(), key.begin(), key.end());
      }
      const render::Camera camera =
          render::frameStates(scene, shown, static_cast<double>(o.width) / o.height);
      auto renderer = render::createOffscreenRenderer(o.width, o.height,
                                                      pictureOptions(scene, camera, low, 2));
      std::vector<render::Image> images;
      std::vector<std::string> labels;
      for (std::size_t i = 0; i < sims.size(); ++i) {
        render::Overlay overlay;
        overlay.trails = histories[i].trails(scene, sims[i]->stepCount());
        overlay.wind = render::WindIndicator{scene.world.wind.velocity, true};
        overlay.time = sims[i]->time();
        images.push_back(renderer->render(scene, sims[i]->states(), camera, overlay));
        labels.push_back(sceneName + " \u00b7 " + names[i] + " \u00b7 t = " +
                         fixed(sims[i]->time(), 3) + " s");
      }
      render::writePng(render::sideBySide(images, labels), o.png);
    }
    if (!o.chart.empty()) {
      static const render::DashStyle dashes[] = {render::DashStyle::Solid,
                                                 render::DashStyle::Dashed,
                                                 render::DashStyle::Dotted,
                                                 render::DashStyle::DashDot};
      static const char* dashNames[] = {"solid", "dashed", "dotted", "dash-dot"};
      const bool byTime = o.chartX == "time";
      render::Chart chart;
      std::string key;
      for (std::size_t i = 0; i < names.size(); ++i) {
        key += (i ? ", " : "") + names[i] + " " + dashNames[i % 4];
      }
      chart.title = sceneName + ": centre-of-mass paths (" + key + ")";
      chart.xLabel = byTime ? "time t (s)" : "horizontal distance from the start (m)";
      chart.yLabel = "height z (m)";
      for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
        if (scene.bodies[b].isStatic) continue;
        for (std::size_t i = 0; i < sims.size(); ++i) {
          const std::vector<Vec3>& path = histories[i].paths()[b];
          if (path.empty()) continue;
          render::ChartSeries s;
          s.label = scene.bodies[b].name + " (" + names[i] + ")";
          // The reference is a wide, light band, so the others' dashes show on top of it even
          // where the paths coincide.
          const Vec3 c = paletteColor(b);
          s.color = i == 0 ? Vec3(c + 0.55 * (Vec3::Ones() - c)) : c;
          s.dash = dashes[i % 4];
          s.width = i == 0 ? 4.0 : 1.8;
          const std::size_t stride = std::max<std::size_t>(1, path.size() / 3000);
          for (std::size_t k = 0; k < path.size(); k += stride) {
            const Vec3 d = path[k] - path[0];
            s.points.emplace_back(byTime ? static_cast<double>(k) * o.dt : std::hypot(d.x(), d.y()),
                                  path[k].z());
          }
          const Vec3 d = path.back() - path[0];
          s.points.emplace_back(
              byTime ? static_cast<double>(path.size() - 1) * o.dt : std::hypot(d.x(), d.y()),
              path.back().z());
          chart.series.push_back(std::move(s));
        }
      }
      render::writePng(render::drawChart(chart, o.width, o.height), o.chart);
    }
  } catch (const std::exception& e) {
    std::cerr << "gale compare: " << e.what() << '\n';
    return kRunError;
  }
  return 0;
}
#endif

int compareScene(const CompareOptions& o) {
  if (!(o.dt > 0.0) || !std::isfinite(o.dt)) {
    std::cerr << "gale compare: --dt must be a finite number > 0 (s)\n";
    return kUsageError;
  }
  if (!(o.duration >= 0.0) || !std::isfinite(o.duration)) {
    std::cerr << "gale compare: --duration must be a finite number >= 0 (s)\n";
    return kUsageError;
  }
  if (!(o.maxDivergence >= 0.0) || !std::isfinite(o.maxDivergence)) {
    std::cerr << "gale compare: --max-divergence must be a finite number >= 0 (m)\n";
    return kUsageError;
  }
  if (o.chartX != "distance" && o.chartX != "time") {
    std::cerr << "gale compare: --chart-x must be 'distance' or 'time'\n";
    return kUsageError;
  }
#if !GALE_HAVE_RENDER
  if (!o.png.empty() || !o.chart.empty()) {
    std::cerr << "gale compare: --png and --chart need the renderer, which this build does not "
                 "include\n";
    return kUsageError;
  }
#endif
  const std::vector<std::string> names = splitList(o.backends);
  if (names.size() < 2) {
    std::cerr << "gale compare: --backends needs at least two names, e.g. ode,bullet\n";
    return kUsageError;
  }
  std::vector<std::unique_ptr<Backend>> backends;
  for (const std::string& name : names) {
    try {
      backends.push_back(createBackend(name));
    } catch (const std::invalid_argument& e) {
      std::cerr << "gale compare: " << e.what() << '\n';
      return kUsageError;
    }
  }
  auto loadedOrError = loadSceneReporting(o.scene);
  if (!loadedOrError) return kRunError;
  LoadedScene& loaded = *loadedOrError;

  // From here a signal only sets a flag (interrupt.h): the run stops after a whole step.
  const InterruptGuard interrupts;
  // The CSV goes to a temporary renamed into place when the run ends (early too, on a numerical
  // fault or a signal: the rows so far are a valid table); removed on any other failure.
  std::optional<AtomicFile> csvFile;
  std::ostream* csv = nullptr;
  if (!o.csv.empty()) {
    try {
      csvFile.emplace(o.csv);
    } catch (const std::runtime_error& e) {
      std::cerr << "gale compare: " << e.what() << '\n';
      return kRunError;
    }
    csv = &csvFile->stream();
    *csv << "t,body,backend,reference,com_distance_m,orientation_deg\n";
    csv->precision(10);
  }
  const auto finishCsv = [&]() {
    if (!csvFile) return 0;
    try {
      csvFile->commit();
    } catch (const std::runtime_error& e) {
      std::cerr << "gale compare: " << e.what() << '\n';
      return kRunError;
    }
    return 0;
  };

  std::vector<std::unique_ptr<Simulation>> sims;
  for (auto& b : backends) sims.push_back(std::make_unique<Simulation>(loaded.scene, *b));
  const Scene& scene = sims[0]->scene();
  const std::size_t bodies = scene.bodies.size();
#if GALE_HAVE_RENDER
  std::vector<RunHistory> histories(sims.size());
  for (std::size_t i = 0; i < sims.size(); ++i) histories[i].start(*sims[i]);
#endif
  // divergence[i][b]: backend i (>= 1) against backend 0.
  std::vector<std::vector<Divergence>> divergence(sims.size(), std::vector<Divergence>(bodies));
  const double degrees = 180.0 / std::numbers::pi;
  double measuredTime = 0.0;  // s, the last time measured (and written to the CSV)
  const auto measure = [&](double t) {
    measuredTime = t;
    for (std::size_t i = 1; i < sims.size(); ++i) {
      for (std::size_t b = 0; b < bodies; ++b) {
        const BodyState& ref = sims[0]->states()[b];
        const BodyState& s = sims[i]->states()[b];
        const double d = (s.com - ref.com).norm();
        const double angle = ref.orientation.normalized().angularDistance(s.orientation.normalized());
        Divergence& v = divergence[i][b];
        v.maxCom = std::max(v.maxCom, d);
        v.finalCom = d;
        v.maxAngle = std::max(v.maxAngle, angle);
        if (!v.firstOver && d > o.maxDivergence) v.firstOver = t;
        if (csv) {
          *csv << t << ',' << scene.bodies[b].name << ',' << names[i] << ',' << names[0] << ','
              << d << ',' << angle * degrees << '\n';
        }
      }
    }
  };
  measure(0.0);
  const long steps = std::lround(o.duration / o.dt);
  const bool picturesWanted = !o.png.empty() || !o.chart.empty();
  const std::string noPictures = picturesWanted ? "; no pictures written" : "";
  for (long k = 1; k <= steps; ++k) {
    for (std::size_t i = 0; i < sims.size(); ++i) {
      try {
        sims[i]->step(o.dt);
      } catch (const NumericalFaultError& e) {
        // The rows so far (up to the previous step, all finite) are kept.
        if (const int rc = finishCsv(); rc != 0) return rc;
        return reportNumericalFault(
            "gale compare", e, names[i],
            (csv ? o.csv + " ends at t = " + fixed(measuredTime, 6) + " s"
                 : std::string("nothing written")) +
                noPictures);
      }
#if GALE_HAVE_RENDER
      histories[i].record(*sims[i]);
#endif
    }
    measure(sims[0]->time());
    if (interruptSignal() != 0) break;
  }
  if (csv) {
    csv->flush();
    if (!*csv) {
      std::cerr << "gale compare: writing " << o.csv << " failed\n";
      return kRunError;
    }
  }
  if (const int rc = finishCsv(); rc != 0) return rc;
  if (interruptSignal() != 0) {
    std::cerr << "gale compare: " << signalName(interruptSignal()) << ": stopped after step "
              << sims[0]->stepCount() << " (t = " << sims[0]->time() << " s)"
              << (csv ? "; " + o.csv + " holds the rows up to there" : std::string())
              << noPictures << '\n';
    return interruptedExitStatus();
  }

  // Report.
  std::size_t nameWidth = 6;
  for (const BodySpec& b : scene.bodies) nameWidth = std::max(nameWidth, b.name.size() + 2);
  std::cout << "gale compare " << std::filesystem::path(o.scene).filename().string() << ": "
            << steps << " steps of " << o.dt << " s (" << sims[0]->time() << " s); threshold "
            << o.maxDivergence << " m\n";
  const std::string over = "first > " + sci(o.maxDivergence) + " m (s)";
  for (std::size_t i = 1; i < sims.size(); ++i) {
    std::cout << '\n' << names[i] << " against " << names[0] << ":\n"
              << pad("body", nameWidth) << pad("max COM distance (m)", 22)
              << pad("final COM distance (m)", 24) << pad("max orientation (deg)", 23) << over
              << '\n';
    for (std::size_t b = 0; b < bodies; ++b) {
      const Divergence& v = divergence[i][b];
      std::cout << pad(scene.bodies[b].name, nameWidth) << pad(sci(v.maxCom), 22)
                << pad(sci(v.finalCom), 24) << pad(sci(v.maxAngle * degrees), 23)
                << (v.firstOver ? fixed(*v.firstOver, 4) : std::string("never")) << '\n';
    }
  }
  std::cout << "\nenergy at t = " << sims[0]->time()
            << " s (J; potential m g.h relative to z = 0):\n"
            << pad("body", nameWidth);
  for (const std::string& n : names) std::cout << pad("kinetic " + n, 18) << pad("potential " + n, 20);
  std::cout << '\n';
  for (std::size_t b = 0; b < bodies; ++b) {
    const BodySpec& body = scene.bodies[b];
    std::cout << pad(body.name, nameWidth);
    for (std::size_t i = 0; i < sims.size(); ++i) {
      const BodyState& s = sims[i]->states()[b];
      if (body.isStatic) {
        std::cout << pad("static", 18) << pad("static", 20);
      } else {
        std::cout << pad(sci(kineticEnergy(body, s)), 18)
                  << pad(sci(potentialEnergy(body, s, scene.world.gravity)), 20);
      }
    }
    std::cout << '\n';
  }

#if GALE_HAVE_RENDER
  if (const int rc = writePictures(o, names, sims, histories); rc != 0) return rc;
#endif

  if (o.maxDivergenceGiven) {
    double worst = 0.0;
    std::string who;
    for (std::size_t i = 1; i < sims.size(); ++i) {
      for (std::size_t b = 0; b < bodies; ++b) {
        if (divergence[i][b].maxCom > worst) {
          worst = divergence[i][b].maxCom;
          who = scene.bodies[b].name + " (" + names[i] + " against " + names[0] + ")";
        }
      }
    }
    if (worst > o.maxDivergence) {
      std::cout << "\ndivergence " << sci(worst) << " m of " << who << " exceeds --max-divergence "
                << sci(o.maxDivergence) << " m\n";
      return kRunError;
    }
  }
  return 0;
}

}  // namespace

Command addCompareCommand(CLI::App& app) {
  auto o = std::make_shared<CompareOptions>();
  CLI::App* cmd = app.add_subcommand(
      "compare", "Run a scene on several backends with the same time step and compare them");
  cmd->add_option("scene", o->scene, "Scene file")->required();
  cmd->add_option("--backends", o->backends,
                  "Comma list of backends; each is compared with the first")
      ->capture_default_str();
  cmd->add_option("--dt", o->dt, "Time step (s)")->capture_default_str();
  cmd->add_option("--duration", o->duration, "Simulated time (s)")->capture_default_str();
  cmd->add_option("--png", o->png, "Final states of the backends side by side, labelled (PNG)");
  cmd->add_option("--chart", o->chart,
                  "Chart of the COM paths, height z against horizontal distance from the start "
                  "(PNG)");
  cmd->add_option("--chart-x", o->chartX,
                  "Horizontal axis of --chart: 'distance' from the start (m) or 'time' (s)")
      ->capture_default_str();
  cmd->add_option("--csv", o->csv,
                  "Per-step divergence table: t, body, backend, reference, COM distance (m), "
                  "orientation difference (deg)");
  CLI::Option* max = cmd->add_option(
      "--max-divergence", o->maxDivergence,
      "COM distance (m) whose first crossing is reported; when given, exit 1 if any body "
      "exceeds it")
      ->capture_default_str();
  cmd->add_option("--width", o->width, "PNG width (pixels, each image)")->capture_default_str()
      ->check(CLI::Range(64, 8192));
  cmd->add_option("--height", o->height, "PNG height (pixels)")->capture_default_str()
      ->check(CLI::Range(64, 8192));
  return {cmd, [o, max] {
            o->maxDivergenceGiven = max->count() > 0;
            return compareScene(*o);
          }};
}

}  // namespace gale::cli
