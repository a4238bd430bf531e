// `gale run SCENE --backend NAME ...`: run a scene on one backend, write CSV and PNG.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "commands.h"
#include "gale/core/atomic_file.h"
#include "gale/core/simulation.h"
#include "gale/core/trajectory.h"
#include "gale/loaders/scene_loader.h"
#include "interrupt.h"
#include "gale/backends/registry.h"
#if GALE_HAVE_RENDER
#include "render_options.h"
#endif

namespace gale::cli {
namespace {

struct RunOptions {
  std::string scene;
  std::string backend;
  double dt = 1.0 / 60.0;
  double duration = 5.0;
  long every = 1;
  std::string csv;
  std::string png;
  int width = 960;
  int height = 540;
  bool stats = false;
#if GALE_HAVE_RENDER
  PictureFlags pictures;
#endif
};

using StatsClock = std::chrono::steady_clock;

double secondsSince(StatsClock::time_point t0) {
  return std::chrono::duration<double>(StatsClock::now() - t0).count();
}

// --stats: where the wall time of the run went, printed to stderr.
struct RunStats {
  double wall = 0.0;    // s, the whole run
  double setup = 0.0;   // s, loading the scene and building it into the engine
  double output = 0.0;  // s, CSV and PNG writing
};

void printStats(const RunStats& r, const Simulation& sim, const std::string& backend) {
  const SimulationTiming& t = sim.timing();
  std::size_t aeroBodies = 0;
  for (const BodySpec& b : sim.scene().bodies)
    if (!b.isStatic && b.aero.kind != AeroKind::None) ++aeroBodies;
  const double stepping = t.aeroSeconds + t.engineSeconds;
  const double other = r.wall - r.setup - stepping - r.output;
  const auto line = [&](const char* what, double seconds) {
    std::fprintf(stderr, "  %-22s %10.6f s  %5.1f %%\n", what, seconds,
                 r.wall > 0.0 ? 100.0 * seconds / r.wall : 0.0);
  };
  const std::size_t bodies = sim.scene().bodies.size();
  std::fprintf(stderr, "gale run: %llu steps, %g s simulated on %s, %zu %s (%zu aerodynamic)\n",
               static_cast<unsigned long long>(t.steps), sim.time(), backend.c_str(), bodies,
               bodies == 1 ? "body" : "bodies", aeroBodies);
  line("wall time", r.wall);
  line("load and build", r.setup);
  line("aerodynamics", t.aeroSeconds);
  line("engine step", t.engineSeconds);
  line("output (CSV, PNG)", r.output);
  line("other", other);
  std::fprintf(stderr, "  %-22s %10.0f /s (%.0f /s counting aerodynamics + engine only)\n",
               "steps per second", r.wall > 0.0 ? double(t.steps) / r.wall : 0.0,
               stepping > 0.0 ? double(t.steps) / stepping : 0.0);
  std::fprintf(stderr, "  %-22s %10.1f (%.1f counting aerodynamics + engine only)\n",
               "real-time factor", r.wall > 0.0 ? sim.time() / r.wall : 0.0,
               stepping > 0.0 ? sim.time() / stepping : 0.0);
}

std::string shortNumber(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", v);
  return buffer;
}

// Flushes the CSV and, for a file, renames it into place; 0, or kRunError with the reason.
int finishCsv(const RunOptions& o, std::ostream* csvOut, std::optional<AtomicFile>& csvFile) {
  if (!csvOut) return 0;
  csvOut->flush();
  if (!*csvOut) {
    std::cerr << "gale run: writing " << o.csv << " failed\n";
    return kRunError;
  }
  if (csvFile) {
    try {
      csvFile->commit();
    } catch (const std::runtime_error& e) {
      std::cerr << "gale run: " << e.what() << '\n';
      return kRunError;
    }
  }
  return 0;
}

int runScene(const RunOptions& o) {
  if (!(o.dt > 0.0) || !std::isfinite(o.dt)) {
    std::cerr << "gale run: --dt must be a finite number > 0 (s)\n";
    return kUsageError;
  }
  if (!(o.duration >= 0.0) || !std::isfinite(o.duration)) {
    std::cerr << "gale run: --duration must be a finite number >= 0 (s)\n";
    return kUsageError;
  }
  if (o.every < 1) {
    std::cerr << "gale run: --every must be >= 1\n";
    return kUsageError;
  }
#if !GALE_HAVE_RENDER
  if (!o.png.empty()) {
    std::cerr << "gale run: --png needs the renderer, which this build does not include\n";
    return kUsageError;
  }
#endif
  const StatsClock::time_point runStart = StatsClock::now();
  RunStats stats;
  std::unique_ptr<gale::Backend> backend;
  try {
    backend = createBackend(o.backend);
  } catch (const std::invalid_argument& e) {
    std::cerr << "gale run: " << e.what() << '\n';
    return kUsageError;
  }
  auto loadedOrError = loadSceneReporting(o.scene);
  if (!loadedOrError) return kRunError;
  LoadedScene& loaded = *loadedOrError;
#if GALE_HAVE_RENDER
  RunPictures pictures(o.pictures, o.png, o.width, o.height, o.scene, o.backend);
  if (const std::string bad = pictures.check(loaded.scene); !bad.empty()) {
    std::cerr << "gale run: " << bad << '\n';
    return kUsageError;
  }
#endif

  // From here a signal only sets a flag (interrupt.h): the run stops after a whole sample.
  const InterruptGuard interrupts;
  // The CSV goes to a temporary beside the target, renamed into place when the run ends (also
  // when it ends early on a numerical fault or a signal, the samples so far being a valid CSV);
  // on any other failure it is removed, and an existing file at the target is never touched.
  std::optional<AtomicFile> csvFile;
  std::ostream* csvOut = nullptr;
  if (o.csv == "-") {
    csvOut = &std::cout;
  } else if (!o.csv.empty()) {
    try {
      csvFile.emplace(o.csv);
    } catch (const std::runtime_error& e) {
      std::cerr << "gale run: " << e.what() << '\n';
      return kRunError;
    }
    csvOut = &csvFile->stream();
    if (!*csvOut) {
      std::cerr << "gale run: cannot write " << o.csv << '\n';
      return kRunError;
    }
  }

  SimulationOptions simOptions;
  simOptions.timing = o.stats;
  Simulation sim(std::move(loaded.scene), *backend, simOptions);
  stats.setup = secondsSince(runStart);
  std::optional<TrajectoryCsvWriter> writer;
  if (csvOut) {
    const StatsClock::time_point outputStart = StatsClock::now();
    writer.emplace(*csvOut);
    writer->write(0.0, sim.scene(), sim.states());
    stats.output += secondsSince(outputStart);
  }
  const long steps = std::lround(o.duration / o.dt);
#if GALE_HAVE_RENDER
  if (pictures.wanted()) {
    const StatsClock::time_point outputStart = StatsClock::now();
    pictures.start(sim, o.duration, o.dt);
    stats.output += secondsSince(outputStart);
  }
#endif
#if GALE_HAVE_RENDER
  const bool picturesWanted = pictures.wanted();
#else
  const bool picturesWanted = false;
#endif
  const std::string noPictures = picturesWanted ? "; no pictures written" : "";
  std::uint64_t written = 0;  // the step of the last sample in the CSV
  for (long k = 1; k <= steps; ++k) {
    try {
      sim.step(o.dt);
    } catch (const NumericalFaultError& e) {
      // The simulation still holds the last finite states: they end the CSV.
      if (writer && written != sim.stepCount()) writer->write(sim.time(), sim.scene(), sim.states());
      if (const int rc = finishCsv(o, csvOut, csvFile); rc != 0) return rc;
      return reportNumericalFault(
          "gale run", e, o.backend,
          (csvOut ? "the CSV ends at the last finite sample (t = " + shortNumber(sim.time()) + " s)"
                  : std::string("nothing written")) +
              noPictures);
    }
    const StatsClock::time_point outputStart = o.stats ? StatsClock::now() : runStart;
    const bool interrupted = interruptSignal() != 0;
    const bool last = k == steps || interrupted;
    if (writer && (k % o.every == 0 || last)) {
      writer->write(sim.time(), sim.scene(), sim.states());
      written = sim.stepCount();
    }
#if GALE_HAVE_RENDER
    if (pictures.wanted()) pictures.observe(sim);
#endif
    if (o.stats) stats.output += secondsSince(outputStart);
    if (interrupted) break;
  }
  const StatsClock::time_point finishStart = StatsClock::now();
  if (const int rc = finishCsv(o, csvOut, csvFile); rc != 0) return rc;
  if (interruptSignal() != 0) {
    std::cerr << "gale run: " << signalName(interruptSignal()) << ": stopped after step "
              << sim.stepCount() << " (t = " << sim.time() << " s)"
              << (csvFile ? "; " + o.csv + " holds the samples up to there" : std::string())
              << noPictures << '\n';
    return interruptedExitStatus();
  }
#if GALE_HAVE_RENDER
  if (const int rc = pictures.finish(sim); rc != 0) return rc;
#endif
  if (o.stats) {
    stats.output += secondsSince(finishStart);
    stats.wall = secondsSince(runStart);
    printStats(stats, sim, o.backend);
  }
  return 0;
}

}  // namespace

Command addRunCommand(CLI::App& app) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Run a scene file on one backend");
  cmd->add_option("scene", o->scene, "Scene file")->required();
  cmd->add_option("--backend,-b", o->backend, "Backend name (see `gale backends`)")->required();
  cmd->add_option("--dt", o->dt, "Time step (s)")->capture_default_str();
  cmd->add_option("--duration", o->duration, "Simulated time (s)")->capture_default_str();
  cmd->add_option("--every", o->every, "Write every N-th step (the first and last always)")
      ->capture_default_str();
  cmd->add_option("--csv", o->csv, "Trajectory CSV file ('-' for standard output)");
  cmd->add_option("--png", o->png, "Render the final state to this PNG file");
  cmd->add_option("--width", o->width, "PNG width (pixels)")->capture_default_str()
      ->check(CLI::Range(16, 8192));
  cmd->add_option("--height", o->height, "PNG height (pixels)")->capture_default_str()
      ->check(CLI::Range(16, 8192));
  cmd->add_flag("--stats", o->stats,
                "Print to stderr the wall time, steps per second, real-time factor and the split "
                "between aerodynamics, engine step and output");
#if GALE_HAVE_RENDER
  addPictureFlags(*cmd, o->pictures);
#endif

  return {cmd, [o] { return runScene(*o); }};
}

}  // namespace gale::cli
