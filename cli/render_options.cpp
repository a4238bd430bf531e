// Pictures of the `gale` program: flags, run history and the writers of PNGs, frames, video and
// strobe pictures (render_options.h).

#include "render_options.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "commands.h"
#include "gale/core/atomic_file.h"
#include "interrupt.h"

namespace gale::cli {

namespace {

constexpr double kArrowHeightFraction = 0.18;  // largest force's arrow, of the picture height
constexpr double kArrowRadiusFraction = 0.005;  // shaft radius, of the picture height
constexpr std::size_t kMaxTrailPoints = 2000;
constexpr std::size_t kMaxKeyStates = 256;

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, sep)) parts.push_back(part);
  if (!text.empty() && text.back() == sep) parts.emplace_back();
  return parts;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t") - a + 1);
}

double parseNumber(const std::string& text, const std::string& what) {
  const std::string t = trim(text);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(t.c_str(), &end);
  if (t.empty() || end != t.c_str() + t.size() || errno == ERANGE || !std::isfinite(v)) {
    throw std::invalid_argument(what + ": '" + text + "' is not a finite number");
  }
  return v;
}

Vec3 parseVector(const std::string& text, const std::string& what) {
  const std::vector<std::string> parts = split(text, ',');
  if (parts.size() != 3) {
    throw std::invalid_argument(what + ": expected x,y,z, got '" + text + "'");
  }
  return Vec3(parseNumber(parts[0], what), parseNumber(parts[1], what),
              parseNumber(parts[2], what));
}

std::string fixed(double v, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

std::string significant(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.3g", v);
  return buffer;
}

// Single-quotes `s` for /bin/sh.
std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

// The 1-2-5 step number closest (in ratio) to x > 0.
double niceStep(double x) {
  const double base = std::pow(10.0, std::floor(std::log10(x)));
  double best = base;
  for (const double m : {2.0, 5.0, 10.0}) {
    if (std::abs(std::log(m * base / x)) < std::abs(std::log(best / x))) best = m * base;
  }
  return best;
}

double shapeLowest(const Shape& shape, const BodyState& s) {
  const Vec3 centre = s.position + s.orientation.normalized() * shape.center;
  return centre.z() - shapeBoundingRadius(shape);
}

}  // namespace

OverlaySet parseOverlays(const std::string& list) {
  OverlaySet set{false, false, false, false};
  for (const std::string& raw : split(list, ',')) {
    const std::string word = trim(raw);
    if (word == "all") {
      set = OverlaySet{};
    } else if (word == "none") {
      set = OverlaySet{false, false, false, false};
    } else if (word == "text") {
      set.text = true;
    } else if (word == "arrows") {
      set.arrows = true;
    } else if (word == "trails") {
      set.trails = true;
    } else if (word == "wind") {
      set.wind = true;
    } else {
      throw std::invalid_argument("--overlays: unknown overlay '" + word +
                                  "' (known: text, arrows, trails, wind, all, none)");
    }
  }
  return set;
}

render::Camera parseCamera(const std::string& text) {
  const std::vector<std::string> parts = split(text, ':');
  if (parts.size() != 2 && parts.size() != 3) {
    throw std::invalid_argument("--camera: expected \"ex,ey,ez:tx,ty,tz[:fov]\", got '" + text +
                                "'");
  }
  render::Camera c;
  c.eye = parseVector(parts[0], "--camera eye");
  c.target = parseVector(parts[1], "--camera target");
  c.up = Vec3::UnitZ();
  if (parts.size() == 3) c.fovYDegrees = parseNumber(parts[2], "--camera field of view");
  if (!(c.fovYDegrees > 0.0 && c.fovYDegrees < 180.0)) {
    throw std::invalid_argument("--camera: the field of view must be in (0, 180) degrees, got " +
                                trim(parts[2]));
  }
  if (!((c.target - c.eye).norm() > 0.0)) {
    throw std::invalid_argument("--camera: eye and target coincide");
  }
  return c;
}

std::string findOnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (path == nullptr || program.empty()) return "";
  for (const std::string& dir : split(path, ':')) {
    const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/" + program;
    if (::access(candidate.c_str(), X_OK) == 0 && !std::filesystem::is_directory(candidate)) {
      return candidate;
    }
  }
  return "";
}

void addPictureFlags(CLI::App& cmd, PictureFlags& f) {
  cmd.add_option("--camera", f.camera,
                 "Camera \"ex,ey,ez:tx,ty,tz[:fov]\": eye and target (m), vertical field of view "
                 "(degrees, default 45), up +Z; default: frame the bodies");
  cmd.add_option("--follow", f.follow,
                 "Keep this body framed: target its centre of mass, eye at the offset of the "
                 "first frame's framing");
  cmd.add_option("--frames", f.frames, "Write numbered PNGs DIR/frame_00000.png, ... at --fps");
  cmd.add_option("--fps", f.fps, "Frames per simulated second for --frames and --video (1/s)")
      ->capture_default_str();
  cmd.add_option("--video", f.video,
                 "Encode the frames to this video file (.mp4) through ffmpeg, which must be on "
                 "PATH");
  cmd.add_option("--strobe", f.strobe,
                 "Multi-exposure picture: the bodies at --strobe-count instants in one PNG, "
                 "older ones faded");
  cmd.add_option("--strobe-count", f.strobeCount, "Exposures of --strobe, evenly over the run")
      ->capture_default_str();
  cmd.add_flag("--strobe-solid", f.strobeSolid, "Draw every exposure of --strobe solid");
  cmd.add_option("--overlays", f.overlays,
                 "Comma list of text, arrows, trails, wind, all, none (text: scene, backend, "
                 "time; arrows: aero forces, drag and lift; trails: COM paths; wind: compass "
                 "and streaks)")
      ->capture_default_str();
  cmd.add_option("--force-scale", f.forceScale,
                 "Force arrow length per force (m/N); 0: the largest force of the run is drawn "
                 "18 % of the picture height")
      ->capture_default_str();
  cmd.add_option("--supersample", f.supersample, "Anti-aliasing factor per axis (1..4)")
      ->capture_default_str();
}

render::RenderOptions pictureOptions(const Scene& scene, const render::Camera& camera,
                                     std::optional<double> lowest, int supersample) {
  render::RenderOptions options;
  options.supersample = supersample;
  // Checker squares of a size that reads at the distance the camera looks at (about 14 along
  // the picture height there).
  options.groundCellSize =
      niceStep(render::visibleHeightAt(camera, (camera.target - camera.eye).norm()) / 14.0);
  if (!scene.world.ground && lowest) {
    // One ground for every picture of the run, just below the lowest point reached.
    double size = 1e-3;
    for (const BodySpec& b : scene.bodies) size = std::max(size, shapeBoundingRadius(b.shape));
    options.groundHeight = *lowest - 0.02 * size;
  }
  return options;
}

// ---------------------------------------------------------------------------------------------

void RunHistory::start(const Simulation& sim) {
  paths_.assign(sim.states().size(), {});
  key_.clear();
  keyStride_ = 1;
  step_ = 0;
  lowest_.reset();
  keep(sim);
}

void RunHistory::record(const Simulation& sim) {
  ++step_;
  keep(sim);
}

void RunHistory::keep(const Simulation& sim) {
  const std::span<const BodyState> states = sim.states();
  const Scene& scene = sim.scene();
  for (std::size_t b = 0; b < states.size() && b < paths_.size(); ++b) {
    paths_[b].push_back(states[b].com);
    if (b < scene.bodies.size() && states[b].position.allFinite()) {
      const double z = shapeLowest(scene.bodies[b].shape, states[b]);
      if (std::isfinite(z)) lowest_ = lowest_ ? std::min(*lowest_, z) : z;
    }
  }
  latest_.assign(states.begin(), states.end());
  if (step_ % keyStride_ == 0) {
    key_.push_back(latest_);
    if (key_.size() >= kMaxKeyStates) {
      // Keep every other one and sample half as often from now on.
      std::vector<std::vector<BodyState>> thinned;
      for (std::size_t i = 0; i < key_.size(); i += 2) thinned.push_back(std::move(key_[i]));
      key_ = std::move(thinned);
      keyStride_ *= 2;
    }
  }
}

std::vector<std::vector<BodyState>> RunHistory::keyStates() const {
  std::vector<std::vector<BodyState>> out = key_;
  if (!latest_.empty()) out.push_back(latest_);
  return out;
}

std::vector<render::Trail> RunHistory::trails(const Scene& scene, std::uint64_t step) const {
  std::vector<render::Trail> out;
  for (std::size_t b = 0; b < paths_.size() && b < scene.bodies.size(); ++b) {
    const std::vector<Vec3>& path = paths_[b];
    const std::size_t n = std::min<std::size_t>(path.size(), static_cast<std::size_t>(step) + 1);
    if (n < 2) continue;
    double moved = 0.0;
    for (std::size_t k = 1; k < n; ++k) moved = std::max(moved, (path[k] - path[0]).norm());
    if (!(moved > 1e-6)) continue;
    render::Trail t;
    t.color = scene.bodies[b].color;
    const std::size_t stride = (n + kMaxTrailPoints - 1) / kMaxTrailPoints;
    for (std::size_t k = 0; k < n; k += stride) t.points.push_back(path[k]);
    if ((n - 1) % stride != 0) t.points.push_back(path[n - 1]);
    out.push_back(std::move(t));
  }
  return out;
}

// ---------------------------------------------------------------------------------------------

RunPictures::RunPictures(PictureFlags flags, std::string png, int width, int height,
                         std::string sceneFile, std::string backend)
    : flags_(std::move(flags)),
      png_(std::move(png)),
      width_(width),
      height_(height),
      sceneLabel_(std::filesystem::path(sceneFile).filename().string()),
      backend_(std::move(backend)) {}

bool RunPictures::wanted() const {
  return !png_.empty() || !flags_.frames.empty() || !flags_.video.empty() ||
         !flags_.strobe.empty();
}

std::string RunPictures::check(const Scene& scene) const {
  try {
    parseOverlays(flags_.overlays);
    if (!flags_.camera.empty()) parseCamera(flags_.camera);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  if (!flags_.camera.empty() && !flags_.follow.empty()) {
    return "--camera and --follow cannot be used together";
  }
  if (!flags_.follow.empty() && !scene.findBody(flags_.follow)) {
    std::string names;
    for (const BodySpec& b : scene.bodies) names += (names.empty() ? "" : ", ") + b.name;
    return "--follow: no body called '" + flags_.follow + "' in the scene (bodies: " + names + ")";
  }
  if (!(flags_.fps > 0.0) || !std::isfinite(flags_.fps)) {
    return "--fps must be a finite number > 0 (frames per simulated second)";
  }
  if (flags_.strobeCount < 2) return "--strobe-count must be >= 2";
  if (!(flags_.forceScale >= 0.0) || !std::isfinite(flags_.forceScale)) {
    return "--force-scale must be a finite number >= 0 (m/N; 0: automatic)";
  }
  if (flags_.supersample < 1 || flags_.supersample > 4) return "--supersample must be in 1..4";
  if (!flags_.video.empty() && findOnPath("ffmpeg").empty()) {
    return "--video needs ffmpeg, which is not installed (not found on PATH); install it, or "
           "write --frames DIR and encode those";
  }
  return "";
}

void RunPictures::start(const Simulation& sim, double duration, double dt) {
  overlays_ = parseOverlays(flags_.overlays);
  if (!flags_.camera.empty()) fixedCamera_ = parseCamera(flags_.camera);
  dt_ = dt;
  steps_ = static_cast<std::uint64_t>(std::max(0L, std::lround(duration / dt)));
  const double end = static_cast<double>(steps_) * dt;
  history_.start(sim);
  previous_.assign(sim.states().begin(), sim.states().end());
  beforeLast_ = previous_;
  initial_ = previous_;
  frameSteps_.clear();
  strobeSteps_.clear();
  frames_.clear();
  strobe_.clear();
  if (!flags_.frames.empty() || !flags_.video.empty()) {
    const auto count = static_cast<std::uint64_t>(std::floor(end * flags_.fps + 1e-9)) + 1;
    for (std::uint64_t k = 0; k < count; ++k) {
      const double t = static_cast<double>(k) / flags_.fps;
      frameSteps_.push_back(std::min<std::uint64_t>(
          steps_, static_cast<std::uint64_t>(std::max(0L, std::lround(t / dt)))));
    }
  }
  if (!flags_.strobe.empty()) {
    const auto n = static_cast<std::uint64_t>(flags_.strobeCount);
    for (std::uint64_t i = 0; i < n; ++i) {
      strobeSteps_.push_back(static_cast<std::uint64_t>(
          std::llround(static_cast<double>(i * steps_) / static_cast<double>(n - 1))));
    }
  }
  // Step 0 is the initial state.
  while (frames_.size() < frameSteps_.size() && frameSteps_[frames_.size()] == 0) {
    frames_.push_back(capture(sim, previous_));
  }
  while (strobe_.size() < strobeSteps_.size() && strobeSteps_[strobe_.size()] == 0) {
    strobe_.push_back(capture(sim, previous_));
  }
}

RunPictures::Sample RunPictures::capture(const Simulation& sim,
                                         std::span<const BodyState> before) const {
  Sample s;
  s.step = sim.stepCount();
  s.time = sim.time();
  s.states.assign(sim.states().begin(), sim.states().end());
  if (s.step > 0) {
    s.forces = render::aeroForceSamples(sim.lastAeroForces(), sim.lastAeroSamples());
    render::carryWithBodies(s.forces, sim.lastAeroForces(), before, s.states);
  }
  return s;
}

void RunPictures::observe(const Simulation& sim) {
  history_.record(sim);
  for (const AppliedForce& f : sim.lastAeroForces()) {
    const double n = f.force.norm();
    if (std::isfinite(n)) largestForce_ = std::max(largestForce_, n);
  }
  const std::uint64_t step = sim.stepCount();
  while (frames_.size() < frameSteps_.size() && frameSteps_[frames_.size()] <= step) {
    frames_.push_back(capture(sim, previous_));
  }
  while (strobe_.size() < strobeSteps_.size() && strobeSteps_[strobe_.size()] <= step) {
    strobe_.push_back(capture(sim, previous_));
  }
  beforeLast_ = std::move(previous_);
  previous_.assign(sim.states().begin(), sim.states().end());
}

render::Camera RunPictures::cameraFor(const Scene& scene, const Sample& sample,
                                      const render::Camera& automatic) const {
  if (fixedCamera_) return *fixedCamera_;
  if (scene.camera && flags_.follow.empty()) {  // the scene file's Camera block
    render::Camera c;
    c.eye = scene.camera->eye;
    c.target = scene.camera->target;
    c.fovYDegrees = scene.camera->fovYDegrees;
    return c;
  }
  if (!flags_.follow.empty()) {
    const std::size_t b = *scene.findBody(flags_.follow);
    const render::Camera first =
        render::frameScene(scene, initial_, static_cast<double>(width_) / height_);
    render::Camera c = first;
    c.target = sample.states[b].com;
    c.eye = c.target + (first.eye - first.target);
    if (!c.target.allFinite()) return first;
    return c;
  }
  return automatic;
}

render::ForceArrowStyle RunPictures::arrowStyle(const render::Camera& camera) const {
  const double vh = render::visibleHeightAt(camera, (camera.target - camera.eye).norm());
  render::ForceArrowStyle style;
  style.metresPerNewton = flags_.forceScale > 0.0
                              ? flags_.forceScale
                              : (largestForce_ > 0.0 ? kArrowHeightFraction * vh / largestForce_
                                                     : 1.0);
  style.radius = kArrowRadiusFraction * vh;
  return style;
}

render::Overlay RunPictures::overlayFor(const Scene& scene, std::span<const Sample* const> samples,
                                        const render::ForceArrowStyle& style,
                                        std::string timeText) const {
  render::Overlay o;
  const Sample& main = *samples.back();
  o.time = main.time;
  if (overlays_.trails) o.trails = history_.trails(scene, main.step);
  if (overlays_.arrows) {
    for (const Sample* s : samples) {
      const std::vector<render::Arrow> arrows = render::forceArrows(s->forces, style);
      o.arrows.insert(o.arrows.end(), arrows.begin(), arrows.end());
    }
  }
  if (overlays_.wind) o.wind = render::WindIndicator{scene.world.wind.velocity, true};
  if (overlays_.text) {
    o.text.push_back(sceneLabel_ + " \u00b7 " + backend_);
    o.text.push_back(std::move(timeText));
    if (overlays_.arrows && largestForce_ > 0.0) {
      o.text.push_back("force arrows: 1 m = " + significant(1.0 / style.metresPerNewton) + " N");
      o.legend.push_back({style.dragColor, "drag"});
      o.legend.push_back({style.liftColor, "lift"});
    }
  }
  return o;
}

std::unique_ptr<render::Renderer> RunPictures::rendererFor(const Scene& scene,
                                                           const render::Camera& camera) const {
  return render::createOffscreenRenderer(
      width_, height_, pictureOptions(scene, camera, history_.lowest(), flags_.supersample));
}

int RunPictures::finish(const Simulation& sim) {
  if (!wanted()) return 0;
  const Scene& scene = sim.scene();
  const double aspect = static_cast<double>(width_) / height_;
  const Sample last = capture(sim, beforeLast_);
  try {
    const std::vector<std::vector<BodyState>> run = history_.keyStates();
    if (!png_.empty()) {
      // With trails the picture frames the whole run, else the final state as before.
      const render::Camera automatic =
          overlays_.trails ? render::frameStates(scene, run, aspect)
                           : render::frameScene(scene, last.states, aspect);
      const render::Camera camera = cameraFor(scene, last, automatic);
      const Sample* one[] = {&last};
      const render::Overlay overlay =
          overlayFor(scene, one, arrowStyle(camera), "t = " + fixed(last.time, 3) + " s");
      render::writePng(rendererFor(scene, camera)->render(scene, last.states, camera, overlay),
                       png_);
    }

    if (!flags_.strobe.empty() && !strobe_.empty()) {
      std::vector<std::vector<BodyState>> shown;
      for (const Sample& s : strobe_) shown.push_back(s.states);
      if (overlays_.trails) shown.insert(shown.end(), run.begin(), run.end());
      const render::Camera camera =
          cameraFor(scene, strobe_.back(), render::frameStates(scene, shown, aspect));
      std::vector<const Sample*> samples;
      for (const Sample& s : strobe_) samples.push_back(&s);
      render::Overlay overlay =
          overlayFor(scene, samples, arrowStyle(camera),
                     "t = 0 to " + fixed(strobe_.back().time, 3) + " s, " +
                         std::to_string(strobe_.size()) + " exposures");
      const double n = static_cast<double>(strobe_.size() - 1);
      for (std::size_t i = 0; i + 1 < strobe_.size(); ++i) {
        const double age = 1.0 - static_cast<double>(i) / n;  // 1 for the oldest
        overlay.exposures.push_back({strobe_[i].states, flags_.strobeSolid ? 0.0 : 0.72 * age});
      }
      render::writePng(
          rendererFor(scene, camera)->render(scene, strobe_.back().states, camera, overlay),
          flags_.strobe);
    }

    if (!frames_.empty()) {
      if (const int rc = writeSequence(scene, run); rc != 0) return rc;
    }
  } catch (const std::exception& e) {
    std::cerr << "gale run: " << e.what() << '\n';
    return kRunError;
  }
  return 0;
}

int RunPictures::writeSequence(const Scene& scene,
                               std::span<const std::vector<BodyState>> run) {
  const double aspect = static_cast<double>(width_) / height_;
  const render::Camera automatic = render::frameStates(scene, run, aspect);
  const render::Camera first = cameraFor(scene, frames_.front(), automatic);
  const render::ForceArrowStyle style = arrowStyle(first);
  const auto renderer = rendererFor(scene, first);
  if (!flags_.frames.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(flags_.frames, ec);
    if (ec) {
      std::cerr << "gale run: cannot create " << flags_.frames << ": " << ec.message() << '\n';
      return kRunError;
    }
  }
  FILE* video = nullptr;
  // ffmpeg writes a temporary beside the video (its name ends like the target's, so ffmpeg picks
  // the same container), renamed into place once ffmpeg succeeded.
  std::optional<AtomicFile> videoFile;
  if (!flags_.video.empty()) {
    try {
      videoFile.emplace(flags_.video);
    } catch (const std::runtime_error& e) {
      std::cerr << "gale run: " << e.what() << '\n';
      return kRunError;
    }
    const std::string command =
        shellQuote(findOnPath("ffmpeg")) + " -y -loglevel error -f rawvideo -pix_fmt rgb24 -s " +
        std::to_string(width_) + "x" + std::to_string(height_) + " -r " +
        significant(flags_.fps) + " -i - -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -pix_fmt yuv420p " +
        shellQuote(videoFile->tempPath());
    std::signal(SIGPIPE, SIG_IGN);  // a failing ffmpeg shows as a write error, not a crash
    video = popen(command.c_str(), "w");
    if (video == nullptr) {
      std::cerr << "gale run: cannot start ffmpeg: " << std::strerror(errno) << '\n';
      return kRunError;
    }
  }
  bool videoOk = true;
  for (std::size_t k = 0; k < frames_.size(); ++k) {
    if (interruptSignal() != 0) {
      // Frames written so far stay (each one whole); the video's temporary is removed.
      if (video != nullptr) pclose(video);
      std::cerr << "gale run: " << signalName(interruptSignal()) << ": stopped after " << k
                << " of " << frames_.size() << " frames\n";
      return interruptedExitStatus();
    }
    const Sample& s = frames_[k];
    const render::Camera camera = cameraFor(scene, s, automatic);
    const Sample* one[] = {&s};
    const render::Image image = renderer->render(scene, s.states, camera,
                                                overlayFor(scene, one, style,
                                                           "t = " + fixed(s.time, 3) + " s"));
    if (!flags_.frames.empty()) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%05zu.png", k);
      render::writePng(image, (std::filesystem::path(flags_.frames) / name).string());
    }
    if (video != nullptr && videoOk) {
      videoOk = std::fwrite(image.rgb.data(), 1, image.rgb.size(), video) == image.rgb.size();
    }
  }
  if (video != nullptr) {
    const int status = pclose(video);
    if (!videoOk || status != 0) {
      std::cerr << "gale run: ffmpeg failed to write " << flags_.video << " (status " << status
                << ")\n";
      return kRunError;
    }
    try {
      videoFile->commit();
    } catch (const std::runtime_error& e) {
      std::cerr << "gale run: " << e.what() << '\n';
      return kRunError;
    }
  }
  return 0;
}

}  // namespace gale::cli
