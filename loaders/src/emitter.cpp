#include "emitter.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <string>

#include "body_blocks.h"

namespace gale::loaders::detail {

const std::vector<std::string_view>& emitterKeys() {
  static const std::vector<std::string_view> kKeys =
      bodyKeys({"Shape", "Radius", "Width", "Length", "Height", "Count", "Pattern", "GridSize",
                "Spacing", "Extent", "Seed", "RandomRotation"});
  return kKeys;
}

namespace {

// The longest suffix an Emitter adds to its Name: '_' and the index of the last copy.
constexpr std::size_t kEmitterSuffixLength = 1 + std::char_traits<char>::length("999999");
static_assert(kMaxSceneBodies <= 1'000'000, "copy indices have at most 6 digits");

// How the copies are laid out.
struct Layout {
  bool grid = true;
  std::size_t count = 0;
  std::array<long, 3> cells{1, 1, 1};  // of the grid
  Vec3 spacing = Vec3::Ones();         // of the grid (m)
  Vec3 extent = Vec3::Zero();          // of the random box (m)
  std::uint64_t seed = 1;
  bool randomRotation = false;
};

// The copies' shape; reports the size keys of the other shapes.
std::optional<BlockKind> emitterShape(Values& v, const Block& b) {
  const auto shape = v.choice(b, "Shape", {"Box", "Sphere", "Cylinder"});
  v.required(b, "Shape");
  if (!shape) return std::nullopt;
  const std::vector<std::vector<std::string_view>> sizeKeys = {
      {"Width", "Length", "Height"}, {"Radius"}, {"Radius", "Height"}};
  for (std::string_view k : {"Radius", "Width", "Length", "Height"}) {
    const auto& own = sizeKeys[*shape];
    if (std::find(own.begin(), own.end(), k) == own.end()) v.requireContext(b, {k}, false, "another Shape");
  }
  const BlockKind kinds[] = {BlockKind::Box, BlockKind::Sphere, BlockKind::Cylinder};
  return kinds[*shape];
}

// The grid's cells from GridSize, checked against Count; false when unusable.
bool gridCount(Values& v, const Block& b, Layout& layout) {
  const std::size_t maxBodies = v.diagnostics().limits().bodies;
  const std::string maxCount = std::to_string(maxBodies);
  const Entry* e = v.required(b, "GridSize");
  if (!e) return false;
  const auto g = v.vec3(b, "GridSize", *e);
  if (!g) return false;
  for (int i = 0; i < 3; ++i) {
    if ((*g)[i] < 1.0 || (*g)[i] != std::floor((*g)[i])) {
      v.error(e->line, "Emitter GridSize: components must be whole numbers >= 1");
      return false;
    }
    if ((*g)[i] > static_cast<double>(maxBodies)) {  // and so within a long
      v.error(e->line, "Emitter GridSize: " + shown(e->value) + " is more than the limit of " +
                           maxCount + " bodies in a scene");
      return false;
    }
    layout.cells[i] = static_cast<long>((*g)[i]);
  }
  const auto& cells = layout.cells;
  const double total = double(cells[0]) * double(cells[1]) * double(cells[2]);
  if (total > static_cast<double>(maxBodies)) {
    v.error(e->line, "Emitter GridSize: " + std::to_string(cells[0]) + " x " +
                         std::to_string(cells[1]) + " x " + std::to_string(cells[2]) +
                         " bodies, more than the limit of " + maxCount + " bodies in a scene");
    return false;
  }
  layout.count = static_cast<std::size_t>(total);
  if (const Entry* c = Values::entry(b, "Count")) {
    const auto n = v.number(b, "Count", *c);
    if (n && *n != total)
      v.error(c->line, "Emitter Count: " + shown(c->value) + " does not match GridSize (" +
                           std::to_string(layout.count) + " bodies)");
  }
  return true;
}

// The number of random copies from Count; false when unusable.
bool randomCount(Values& v, const Block& b, Layout& layout) {
  const std::size_t maxBodies = v.diagnostics().limits().bodies;
  const Entry* c = v.required(b, "Count");
  if (!c) return false;
  const auto n = v.number(b, "Count", *c);
  if (!n) return false;
  if (*n < 1.0 || *n != std::floor(*n) || *n > static_cast<double>(maxBodies)) {
    v.error(c->line, "Emitter Count: must be a whole number in [1, " + std::to_string(maxBodies) + "]");
    return false;
  }
  layout.count = static_cast<std::size_t>(*n);
  v.required(b, "Extent");
  return true;
}

// The layout's other keys: Spacing, Extent, Seed, RandomRotation.
void readPlacement(Values& v, const Block& b, Layout& layout) {
  if (layout.grid) {
    if (const Entry* e = v.required(b, "Spacing"))
      if (auto sp = v.vec3(b, "Spacing", *e)) layout.spacing = *sp;
  }
  if (auto ex = v.getVec3(b, "Extent")) {
    if (ex->minCoeff() < 0.0)
      v.error(Values::entry(b, "Extent")->line, "Emitter Extent: components must be >= 0");
    layout.extent = *ex;
  }
  layout.seed = v.seed(b, "Seed").value_or(1);
  layout.randomRotation = v.getFlag(b, "RandomRotation").value_or(false);
}

// Whether the copies fit the whole scene's body limit, before a single copy is made.
bool withinBodyLimit(SceneBuild& build, const Block& b, const Layout& layout) {
  const std::size_t limit = build.values.diagnostics().limits().bodies;
  const std::size_t others = build.explicitBodies + build.emittedBodies;
  if (others + layout.count <= limit) return true;
  const Entry* c = Values::entry(b, layout.grid ? "GridSize" : "Count");
  build.values.error(c ? c->line : b.line,
                     "Emitter: " + std::to_string(layout.count) + " bodies and the scene's other " +
                         std::to_string(others) + " are more than the limit of " +
                         std::to_string(limit) + " bodies in a scene");
  return false;
}

// Deterministic uniform numbers in [0, 1) from (seed, index), independent of the library.
class Uniform {
 public:
  explicit Uniform(std::uint64_t seed) : state_(seed * 0x9e3779b97f4a7c15ull + 0x632be59bd9b4e019ull) {}
  double operator()() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  }

 private:
  std::uint64_t state_;
};

// Places copy `i` of the layout, its first point or lowest corner at `origin`.
void place(const Layout& layout, std::size_t i, const Vec3& origin, Uniform& uniform, BodySpec& body) {
  if (layout.grid) {
    const auto& cells = layout.cells;
    const long ix = long(i) % cells[0], iy = (long(i) / cells[0]) % cells[1],
               iz = long(i) / (cells[0] * cells[1]);
    const Vec3& sp = layout.spacing;
    body.position = origin + Vec3(ix * sp.x(), iy * sp.y(), iz * sp.z());
    return;
  }
  const Vec3 u(uniform(), uniform(), uniform());
  body.position = origin + layout.extent.cwiseProduct(u);
  if (layout.randomRotation) {
    // Uniform random rotation (Shoemake's method).
    const double u1 = uniform(), u2 = 2.0 * std::numbers::pi * uniform(),
                 u3 = 2.0 * std::numbers::pi * uniform();
    const double a = std::sqrt(1.0 - u1), c = std::sqrt(u1);
    body.orientation = Quat(c * std::cos(u3), a * std::sin(u2), a * std::cos(u2), c * std::sin(u3));
  }
}

void expand(SceneBuild& build, const Block& b, const Layout& layout, const BodySpec& prototype) {
  const int nameLine = Values::entry(b, "Name")->line;
  Uniform uniform(layout.seed);
  std::vector<BodySpec>& bodies = build.scene.bodies;
  bodies.reserve(bodies.size() + layout.count);
  for (std::size_t i = 0; i < layout.count; ++i) {
    BodySpec body = prototype;
    body.name = prototype.name + "_" + std::to_string(i);
    place(layout, i, prototype.position, uniform, body);
    if (!body.position.allFinite()) {
      build.values.error(b.line, "Emitter: the position of " + body.name +
                                     " overflows (Position, Spacing or Extent too large)");
      return;
    }
    build.registerName("Emitter", body.name, nameLine);
    bodies.push_back(std::move(body));
  }
}

}  // namespace

void buildEmitter(SceneBuild& build, const Block& b) {
  Values& v = build.values;
  const auto kind = emitterShape(v, b);
  if (!kind) return;
  Layout layout;
  layout.grid = v.choice(b, "Pattern", {"Grid", "Random"}).value_or(0) == 0;
  v.requireContext(b, {"GridSize", "Spacing"}, layout.grid, "'Pattern: Grid'");
  v.requireContext(b, {"Extent", "Seed", "RandomRotation"}, !layout.grid, "'Pattern: Random'");
  if (!(layout.grid ? gridCount(v, b, layout) : randomCount(v, b, layout))) return;
  readPlacement(v, b, layout);
  if (!withinBodyLimit(build, b, layout)) return;
  build.emittedBodies += layout.count;
  if (const Entry* name = Values::entry(b, "Name"); name && !v.nameFits(b, *name, kEmitterSuffixLength))
    return;
  if (auto prototype = buildBody(build, b, *kind)) expand(build, b, layout, *prototype);
}

}  // namespace gale::loaders::detail
