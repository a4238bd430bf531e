#include "gale/loaders/scene_loader.h"
#include "gale/loaders/scene_overrides.h"

#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "apply_overrides.h"
#include "body_blocks.h"
#include "bounded_file.h"
#include "diagnostics.h"
#include "emitter.h"
#include "joint_blocks.h"
#include "lexer.h"
#include "scene_build.h"
#include "schema.h"
#include "world_blocks.h"

namespace gale {

std::string SceneDiagnostic::str() const {
  if (line > 0) return file + ":" + std::to_string(line) + ": " + text;
  return file + ": " + text;
}

namespace {

using namespace loaders::detail;

std::string joinDiagnostics(const std::vector<SceneDiagnostic>& errors) {
  std::string out;
  for (const SceneDiagnostic& e : errors) {
    if (!out.empty()) out += '\n';
    out += e.str();
  }
  return out;
}

// Whether `b` is the first block of its type, of which a scene has at most one; reports it
// otherwise. `firstLine` is the first one's line, 0 before it.
bool firstOfItsKind(Diagnostics& d, const Block& b, int& firstLine) {
  if (firstLine) {
    d.error(b.line, std::string(b.schema->name) + ": a scene has at most one " +
                        std::string(b.schema->name) + " block (first on line " +
                        std::to_string(firstLine) + ")");
    return false;
  }
  firstLine = b.line;
  return true;
}

// Pass 2: the scene from the blocks, in the file's order but for Gust, Vortex, Thermal and
// Downwash blocks (after the World
// block, whose place in the file does not matter) and joints (after all bodies, so joints may
// name bodies defined later).
Scene buildScene(const LexedScene& lexed, Diagnostics& d) {
  SceneBuild build(d);
  build.scene.source = d.source();
  build.explicitBodies = lexed.explicitBodies;
  int worldLine = 0, cameraLine = 0;
  for (const Block& b : lexed.blocks) {
    switch (b.schema->kind) {
      case BlockKind::World:
        if (firstOfItsKind(d, b, worldLine)) buildWorld(build, b);
        break;
      case BlockKind::Camera:
        if (firstOfItsKind(d, b, cameraLine)) buildCamera(build, b);
        break;
      case BlockKind::Box:
      case BlockKind::Sphere:
      case BlockKind::Cylinder:
        addBody(build, b);
        break;
      case BlockKind::Emitter:
        buildEmitter(build, b);
        break;
      default:
        break;  // Gust, local wind and joint blocks: below
    }
  }
  for (const Block& b : lexed.blocks) {
    if (b.schema->kind == BlockKind::Gust) buildGust(build, b);
    if (b.schema->kind == BlockKind::Vortex) buildVortex(build, b);
    if (b.schema->kind == BlockKind::Thermal) buildThermal(build, b);
    if (b.schema->kind == BlockKind::Downwash) buildDownwash(build, b);
  }
  buildJoints(build, lexed.blocks);
  return std::move(build.scene);
}

}  // namespace

SceneError::SceneError(std::vector<SceneDiagnostic> errors)
    : std::runtime_error(joinDiagnostics(errors)), errors_(std::move(errors)) {}

LoadedScene parseScene(std::string_view text, const std::string& sourceName,
                       const SceneLimits& limits) {
  return parseScene(text, sourceName, limits, {});
}

LoadedScene parseScene(std::string_view text, const std::string& sourceName,
                       const SceneLimits& limits, std::span<const SceneOverride> overrides) {
  Diagnostics d(sourceName, limits);
  LexedScene lexed = splitBlocks(text, d);
  if (!lexed.stopped) applyOverrides(lexed, overrides, d);
  Scene scene;
  if (!lexed.stopped) scene = buildScene(lexed, d);  // also after errors, to report them all
  std::vector<SceneDiagnostic> warnings = d.finish();
  return {std::move(scene), std::move(warnings)};
}

LoadedScene loadSceneFile(const std::string& path, const SceneLimits& limits) {
  return loadSceneFile(path, limits, {});
}

LoadedScene loadSceneFile(const std::string& path, const SceneLimits& limits,
                          std::span<const SceneOverride> overrides) {
  const std::size_t maxBytes = clamped(limits).bytes;
  const std::string text = readBoundedFile(
      path, maxBytes, "scene file", [maxBytes](std::optional<std::uintmax_t> size) {
        return sizeProblem(size ? std::to_string(*size) : "over " + std::to_string(maxBytes),
                           maxBytes);
      });
  return parseScene(text, path, limits, overrides);
}

std::vector<SceneKeyInfo> acceptedSceneKeys() {
  std::vector<SceneKeyInfo> out;
  for (const BlockSchema& s : schemas())
    for (std::string_view k : s.keys) out.push_back({s.name, k});
  return out;
}

}  // namespace gale
