#pragma once
// Pictures of the `gale` program, shared by `gale run` and `gale compare`: the camera and
// overlay flags, the history of a run kept for trails and framing, and RunPictures, which
// records a run and writes its final PNG, numbered frames, a video through ffmpeg and a strobe
// picture.

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "gale/core/simulation.h"
#include "gale/render/forces.h"
#include "gale/render/renderer.h"

namespace gale::cli {

/// Which overlays a picture gets (--overlays).
struct OverlaySet {
  bool text = true;    ///< Scene file, backend, simulated time (s), force scale.
  bool arrows = true;  ///< Aerodynamic force arrows, drag and lift.
  bool trails = true;  ///< COM paths of the moving bodies.
  bool wind = true;    ///< Wind compass and streaks.
};

/// Parses a comma list of `text`, `arrows`, `trails`, `wind`, `all`, `none`.
/// Throws std::invalid_argument naming the bad word.
OverlaySet parseOverlays(const std::string& list);

/// Parses "ex,ey,ez:tx,ty,tz[:fov]": eye and target (world, m) and the vertical field of view
/// (degrees, default 45); up is +Z. Throws std::invalid_argument with the reason.
render::Camera parseCamera(const std::string& text);

/// Full path of executable `program` found in a directory of $PATH, or empty.
std::string findOnPath(const std::string& program);

/// Renderer settings for pictures of a run seen from `camera`: `supersample`, ground squares
/// sized for the distance the camera looks at (a 1-2-5 step near 1/14 of the visible height
/// there), and for a scene without a ground one fixed just below `lowest` (m), the lowest point
/// of the run.
render::RenderOptions pictureOptions(const Scene& scene, const render::Camera& camera,
                                     std::optional<double> lowest, int supersample);

/// The picture flags of `gale run` (see addPictureFlags for their meaning).
struct PictureFlags {
  std::string camera;        ///< --camera "ex,ey,ez:tx,ty,tz[:fov]" (m, m, degrees).
  std::string follow;        ///< --follow BODY: target its COM, eye offset of the first framing.
  std::string frames;        ///< --frames DIR: frame_00000.png, ... at --fps.
  double fps = 30.0;         ///< --fps: frames per simulated second (1/s, > 0).
  std::string video;         ///< --video FILE.mp4 through ffmpeg.
  std::string strobe;        ///< --strobe FILE.png multi-exposure picture.
  int strobeCount = 8;       ///< --strobe-count: exposures, evenly spaced over the run (>= 2).
  bool strobeSolid = false;  ///< --strobe-solid: older exposures not faded.
  std::string overlays = "all";  ///< --overlays LIST.
  double forceScale = 0.0;   ///< --force-scale (m/N); 0: automatic.
  int supersample = 2;       ///< --supersample (1..4).
};

/// Registers the picture flags on `cmd`.
void addPictureFlags(CLI::App& cmd, PictureFlags& flags);

/// What a run leaves for pictures: every body's COM after every step (trails) and a thinned
/// series of whole states (framing a whole run), plus the lowest point any body reached.
class RunHistory {
 public:
  /// Forgets everything and records the simulation's current (initial) state as step 0.
  void start(const Simulation& sim);
  /// Records the state after a step.
  void record(const Simulation& sim);
  /// COM (world, m) of body b after step k: paths()[b][k].
  const std::vector<std::vector<Vec3>>& paths() const { return paths_; }
  /// At most about 256 whole states spread over the run, the last one always the latest state.
  std::vector<std::vector<BodyState>> keyStates() const;
  /// Lowest z (m) of any body's shape over the run, or empty.
  std::optional<double> lowest() const { return lowest_; }
  /// Trails of the moving bodies up to step `step` (inclusive), at most 2000 points each, in
  /// the bodies' colours; bodies that never moved more than 1e-6 m get none.
  std::vector<render::Trail> trails(const Scene& scene, std::uint64_t step) const;

 private:
  void keep(const Simulation& sim);
  std::vector<std::vector<Vec3>> paths_;
  std::vector<std::vector<BodyState>> key_;
  std::vector<BodyState> latest_;
  std::uint64_t keyStride_ = 1;
  std::uint64_t step_ = 0;
  std::optional<double> lowest_;
};

/// Records one run for the pictures asked for and writes them when it ends.
///
/// Frames are sampled at `fps` per simulated second, frame k at the step nearest k / fps
/// (k = 0 .. floor(end * fps)); the strobe takes `strobeCount` exposures evenly over [0, end].
/// The force arrows of a sampled state are the aerodynamic forces handed to the engine in the
/// step that led to it, moved rigidly with their bodies (none at t = 0). Their scale, unless
/// given, draws the largest force of the whole run 18 % of the picture height (at the camera's
/// target distance). Without --camera or --follow, sequences and strobe pictures keep one camera
/// framing everything they show, and a scene without a ground gets one fixed just below the
/// lowest point of the run.
class RunPictures {
 public:
  /// `png`: final picture (may be empty); `width` x `height`: pixels; `sceneFile` and `backend`
  /// label the text overlay.
  RunPictures(PictureFlags flags, std::string png, int width, int height, std::string sceneFile,
              std::string backend);
  /// A usage error in the flags for `scene` (bad camera, unknown body, missing ffmpeg, ...),
  /// or empty.
  std::string check(const Scene& scene) const;
  /// True when any picture is asked for.
  bool wanted() const;
  /// Starts recording `sim` (at its initial state) for a run of round(duration / dt) steps.
  void start(const Simulation& sim, double duration, double dt);
  /// Records after each step.
  void observe(const Simulation& sim);
  /// Renders and writes every picture; 0, or kRunError with the reason on stderr.
  int finish(const Simulation& sim);

 private:
  struct Sample {
    std::uint64_t step = 0;
    double time = 0.0;  ///< s.
    std::vector<BodyState> states;
    std::vector<render::ForceSample> forces;
  };
  // The current state of `sim`, with the forces of its last step (computed by `sim` from
  // `before`, the states the step started from) drawn where they now are on their bodies.
  Sample capture(const Simulation& sim, std::span<const BodyState> before) const;
  // The explicit camera, the follow camera at `sample`, or `automatic`.
  render::Camera cameraFor(const Scene& scene, const Sample& sample,
                           const render::Camera& automatic) const;
  render::ForceArrowStyle arrowStyle(const render::Camera& camera) const;
  // Overlay of a picture showing `samples` (the last is the main state).
  render::Overlay overlayFor(const Scene& scene, std::span<const Sample* const> samples,
                             const render::ForceArrowStyle& style, std::string timeText) const;
  // A renderer whose ground suits `camera` and the run.
  std::unique_ptr<render::Renderer> rendererFor(const Scene& scene,
                                                const render::Camera& camera) const;
  int writeSequence(const Scene& scene, std::span<const std::vector<BodyState>> run);

  PictureFlags flags_;
  OverlaySet overlays_;
  std::optional<render::Camera> fixedCamera_;
  std::string png_;
  int width_;
  int height_;
  std::string sceneLabel_;
  std::string backend_;
  double dt_ = 0.0;
  std::uint64_t steps_ = 0;
  RunHistory history_;
  std::vector<BodyState> previous_;    ///< States after the latest step.
  std::vector<BodyState> beforeLast_;  ///< States before the latest step.
  std::vector<std::uint64_t> frameSteps_;
  std::vector<std::uint64_t> strobeSteps_;
  std::vector<Sample> frames_;
  std::vector<Sample> strobe_;
  std::vector<BodyState> initial_;
  double largestForce_ = 0.0;  ///< N.
};

}  // namespace gale::cli
