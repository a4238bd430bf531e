// Whole-scene benchmarks on every compiled backend: one simulation step of the wind-blown
// particle scene with aerodynamics on and off, memory per body, loading a large scene from text,
// and the baseball pitch against real time.

#include <malloc.h>
#include <unistd.h>

#include <chrono>
#include <cstddef>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "gale/core/simulation.h"
#include "gale/loaders/scene_loader.h"
#include "particle_scene.h"
#include "gale/backends/registry.h"

namespace gale::bench {
namespace {

constexpr double kDt = 1.0 / 60.0;
constexpr int kWarmupSteps = 10;  // contacts made, bodies rolling

using Clock = std::chrono::steady_clock;

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// Resident set size (bytes), from /proc/self/statm.
double residentBytes() {
  long pages = 0, resident = 0;
  if (std::FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE));
}

// Bytes the C heap has handed out and not taken back (glibc).
double heapBytes() {
  const struct mallinfo2 m = mallinfo2();
  return static_cast<double>(m.uordblks + m.hblkhd);
}

// One Simulation::step of the particle scene. Args: N, aero (0/1).
void particleStep(benchmark::State& state, const std::string& backendName) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const bool aero = state.range(1) != 0;
  auto backend = createBackend(backendName);
  SimulationOptions options;
  options.timing = true;
  Simulation sim(particleScene(n, aero), *backend, options);
  for (int k = 0; k < kWarmupSteps; ++k) sim.step(kDt);
  sim.resetTiming();
  for (auto _ : state) sim.step(kDt);
  const SimulationTiming& timing = sim.timing();
  const double steps = static_cast<double>(timing.steps);
  state.counters["bodies"] = static_cast<double>(n);
  state.counters["aero_us"] = 1e6 * timing.aeroSeconds / steps;
  state.counters["engine_us"] = 1e6 * timing.engineSeconds / steps;
  state.counters["ns_per_body"] = benchmark::Counter(
      static_cast<double>(n) * static_cast<double>(state.iterations()) * 1e-9,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// Aerodynamics on and off stepped alternately in one loop, so that both see the same machine
// load: the ratio is the aerodynamic overhead. The reported time is the aero-on step.
void aeroOverhead(benchmark::State& state, const std::string& backendName) {
  const auto n = static_cast<std::size_t>(state.range(0));
  auto backendOn = createBackend(backendName);
  auto backendOff = createBackend(backendName);
  SimulationOptions options;
  options.timing = true;
  Simulation on(particleScene(n, true), *backendOn, options);
  Simulation off(particleScene(n, false), *backendOff, options);
  for (int k = 0; k < kWarmupSteps; ++k) {
    on.step(kDt);
    off.step(kDt);
  }
  on.resetTiming();
  off.resetTiming();
  double onSeconds = 0.0, offSeconds = 0.0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    on.step(kDt);
    const auto t1 = Clock::now();
    off.step(kDt);
    const auto t2 = Clock::now();
    onSeconds += seconds(t1 - t0);
    offSeconds += seconds(t2 - t1);
    state.SetIterationTime(seconds(t1 - t0));
  }
  const double iters = static_cast<double>(state.iterations());
  state.counters["on_ms"] = 1e3 * onSeconds / iters;
  state.counters["off_ms"] = 1e3 * offSeconds / iters;
  state.counters["overhead_pct"] = 100.0 * (onSeconds - offSeconds) / offSeconds;
  // The split inside the steps (Simulation's timing): is the difference the aerodynamic pass, or
  // the engine's own step?
  state.counters["on_aero_ms"] = 1e3 * on.timing().aeroSeconds / iters;
  state.counters["on_engine_ms"] = 1e3 * on.timing().engineSeconds / iters;
  state.counters["off_engine_ms"] = 1e3 * off.timing().engineSeconds / iters;
}

// Memory of N particles: the engine alone (backend + buildScene) and the whole Simulation
// (engine plus gale's copies: scene, aero bindings, states, forces).
void memoryPerBody(benchmark::State& state, const std::string& backendName) {
  const auto n = static_cast<std::size_t>(state.range(0));
  double engineRss = 0, engineHeap = 0, simRss = 0, simHeap = 0;
  for (auto _ : state) {
    Scene scene = particleScene(n, true);
    malloc_trim(0);
    const double rss0 = residentBytes(), heap0 = heapBytes();
    {
      auto backend = createBackend(backendName);
      buildScene(scene, *backend);
      engineRss = residentBytes() - rss0;
      engineHeap = heapBytes() - heap0;
    }
    malloc_trim(0);
    const double rss1 = residentBytes(), heap1 = heapBytes();
    {
      auto backend = createBackend(backendName);
      Simulation sim(std::move(scene), *backend);
      sim.step(kDt);
      simRss = residentBytes() - rss1;
      simHeap = heapBytes() - heap1;
    }
  }
  const double bodies = static_cast<double>(n);
  state.counters["engine_heap_B_per_body"] = engineHeap / bodies;
  state.counters["engine_rss_B_per_body"] = engineRss / bodies;
  state.counters["sim_heap_B_per_body"] = simHeap / bodies;
  state.counters["sim_rss_B_per_body"] = simRss / bodies;
}

// The baseball pitch (0.45 s of flight) from an empty backend to the plate, without rendering.
// Arg: steps per second. real_time_factor = simulated time / wall time, construction included.
void baseball(benchmark::State& state, const std::string& backendName) {
  const double dt = 1.0 / static_cast<double>(state.range(0));
  const long steps = std::lround(kBaseballFlight / dt);
  const Scene scene = baseballScene();
  double stepSeconds = 0.0;
  for (auto _ : state) {
    auto backend = createBackend(backendName);
    Simulation sim(scene, *backend);
    const auto t0 = Clock::now();
    for (long k = 0; k < steps; ++k) sim.step(dt);
    stepSeconds += seconds(Clock::now() - t0);
    benchmark::DoNotOptimize(sim.states().data());
  }
  const double runs = static_cast<double>(state.iterations());
  const double simulated = static_cast<double>(steps) * dt * runs;
  state.counters["real_time_factor"] =
      benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["steps_only_rtf"] = simulated / stepSeconds;
  state.counters["step_us"] = 1e6 * stepSeconds / (static_cast<double>(steps) * runs);
}

}  // namespace

// Called from main (bench_main.cpp): the backend table is not ready during static
// initialisation, so these cannot register themselves the way BENCHMARK() does.
void registerSceneBenchmarks() {
  for (const std::string& name : availableBackends()) {
    benchmark::RegisterBenchmark(("BM_ParticleStep/" + name).c_str(), particleStep, name)
        ->ArgNames({"n", "aero"})
        ->ArgsProduct({{100, 1000, 10000}, {0, 1}})
        ->Unit(benchmark::kMillisecond)
        ->MinTime(0.2);
    benchmark::RegisterBenchmark(("BM_AeroOverhead/" + name).c_str(), aeroOverhead, name)
        ->ArgName("n")
        ->Arg(100)
        ->Arg(1000)
        ->Arg(10000)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond)
        ->MinTime(0.3);
    benchmark::RegisterBenchmark(("BM_MemoryPerBody/" + name).c_str(), memoryPerBody, name)
        ->ArgName("n")
        ->Arg(10000)
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_Baseball/" + name).c_str(), baseball, name)
        ->ArgName("steps_per_s")
        ->Arg(60)
        ->Arg(240)
        ->Unit(benchmark::kMicrosecond);
  }
}

namespace {

// Parsing a 10 000-body scene from text (the text is generated once, outside the timing).
void BM_LoadScene(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const std::string text = particleSceneText(n);
  for (auto _ : state) {
    LoadedScene loaded = parseScene(text, "particles.scene");
    benchmark::DoNotOptimize(loaded.scene.bodies.data());
  }
  state.counters["bodies"] = static_cast<double>(n);
  state.counters["MB_per_s"] = benchmark::Counter(
      static_cast<double>(text.size()) * static_cast<double>(state.iterations()) * 1e-6,
      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LoadScene)->Arg(10000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace gale::bench
