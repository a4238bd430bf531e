#include "gale/loaders/scene_loader.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <string>
#include <utility>

namespace gale {

std::string SceneDiagnostic::str() const {
  if (line > 0) return file + ":" + std::to_string(line) + ": " + text;
  return file + ": " + text;
}

namespace {

std::string joinDiagnostics(const std::vector<SceneDiagnostic>& errors) {
  std::string out;
  for (const SceneDiagnostic& e : errors) out += (out.empty() ? "" : "\n") + e.str();
  return out;
}

// ---- schema ---------------------------------------------------------------------------------

enum class BlockKind {
  World, Gust, Camera, Box, Sphere, Cylinder, Emitter, BallAndSocketJoint, HingeJoint, FixedJoint
};

struct BlockSchema {
  BlockKind kind;
  std::string_view name;
  std::vector<std::string_view> keys;
};

const std::vector<BlockSchema>& schemas() {
  static const std::vector<std::string_view> kBodyKeys = {
      "Name",          "Density",         "Mass",           "Position",
      "Rotation",      "CGOffset",        "LinearVelocity", "AngularVelocity",
      "Static",        "Color",           "AeroPrimitive",  "DragCoefficient",
      "DragLaw",       "Magnus",          "ZeroLiftDrag",   "OswaldEfficiency",
      "LiftSlope",     "StallAngle",      "AeroRadius",     "AeroLength",
      "AeroSize",      "AeroCenter"};
  auto with = [](std::vector<std::string_view> extra) {
    std::vector<std::string_view> keys = kBodyKeys;
    keys.insert(keys.begin() + 1, extra.begin(), extra.end());
    return keys;
  };
  static const std::vector<BlockSchema> kSchemas = {
      {BlockKind::World,
       "World",
       {"Gravity", "Fluid", "FluidDensity", "FluidViscosity", "Altitude", "DragLaw", "Wind",
        "WindProfile", "WindReferenceHeight", "WindExponent", "WindRoughness",
        "TurbulenceIntensity", "TurbulenceLength", "TurbulenceSpeed", "TurbulenceSeed", "Ground",
        "GroundHeight", "GroundFriction", "GroundRestitution"}},
      {BlockKind::Gust, "Gust", {"Start", "Duration", "Amplitude"}},
      {BlockKind::Box, "Box", with({"Length", "Width", "Height"})},
      {BlockKind::Sphere, "Sphere", with({"Radius"})},
      {BlockKind::Cylinder, "Cylinder", with({"Radius", "Height"})},
      {BlockKind::Camera, "Camera", {"Eye", "Target", "FieldOfView"}},
      {BlockKind::Emitter, "Emitter",
       with({"Shape", "Radius", "Width", "Length", "Height", "Count", "Pattern", "GridSize",
             "Spacing", "Extent", "Seed", "RandomRotation"})},
      {BlockKind::HingeJoint,
       "HingeJoint",
       {"Name", "RigidBody1", "RigidBody2", "WorldLocation", "WorldAxis", "LowerLimit",
        "UpperLimit"}},
      {BlockKind::FixedJoint, "FixedJoint", {"Name", "RigidBody1", "RigidBody2"}},
      {BlockKind::BallAndSocketJoint,
       "BallAndSocketJoint",
       {"Name", "RigidBody1", "RigidBody2", "WorldLocation"}},
  };
  return kSchemas;
}

std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (same ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// Suggestions compare words of at most this many characters. Each comparison costs the product
// of the two lengths, taken from a budget of one load: bad references among a million body names
// must not cost a million comparisons each. Past the budget, messages come without suggestions.
constexpr std::size_t kMaxSuggestionLength = 64;
constexpr std::size_t kSuggestionBudget = 20'000'000;

// " (did you mean 'X'?)" for the closest candidate within a small distance, else "".
std::string suggestion(std::string_view word, const std::vector<std::string_view>& candidates,
                       std::size_t& budget) {
  if (word.size() > kMaxSuggestionLength) return {};
  std::string_view best;
  std::size_t bestDistance = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (std::string_view c : candidates) {
    const std::size_t lengthGap = c.size() > word.size() ? c.size() - word.size() : word.size() - c.size();
    if (c.size() > kMaxSuggestionLength || lengthGap >= bestDistance) continue;
    const std::size_t cost = (word.size() + 1) * (c.size() + 1);
    if (cost > budget) return {};
    budget -= cost;
    const std::size_t d = editDistance(word, c);
    if (d < bestDistance) {
      bestDistance = d;
      best = c;
    }
  }
  return best.empty() ? std::string() : " (did you mean '" + std::string(best) + "'?)";
}

// A token as quoted in a message: long ones are cut (they are up to kMaxSceneTokenLength long).
std::string shown(std::string_view s) {
  constexpr std::size_t kShown = 60;
  if (s.size() <= kShown) return std::string(s);
  return std::string(s.substr(0, kShown)) + "... (" + std::to_string(s.size()) + " characters)";
}

std::string hexByte(unsigned char c) {
  const char* digits = "0123456789abcdef";
  return std::string("0x") + digits[c >> 4] + digits[c & 15];
}

// `v` scaled to unit length, or `v` itself when its length is 1 to rounding: normalising again
// would move it by an ulp, and a scene written out and read back would not be the same.
template <typename T>
T unitLength(const T& v) {
  const double n = v.norm();
  return std::abs(n - 1.0) <= 4.0 * std::numeric_limits<double>::epsilon() ? v : v.normalized();
}

// Each limit at most its default (see SceneLimits); the error limit at least 1.
SceneLimits clamped(const SceneLimits& l) {
  const SceneLimits d;
  return {std::min(l.bytes, d.bytes),   std::min(l.tokenLength, d.tokenLength),
          std::min(l.nameLength, d.nameLength), std::min(l.bodies, d.bodies),
          std::min(l.joints, d.joints), std::min(l.gusts, d.gusts),
          std::clamp<std::size_t>(l.errors, 1, d.errors)};
}

std::string sizeProblem(const std::string& size, std::size_t limit) {
  return "the scene is " + size + " bytes, more than the limit of " + std::to_string(limit) +
         " bytes" + (limit % (1 << 20) == 0 ? " (" + std::to_string(limit >> 20) + " MiB)" : "");
}

enum class NumberStatus { Ok, NotANumber, TooLarge, TooSmall, NotFinite };

// Reads a whole decimal number into x.
NumberStatus readNumber(std::string_view s, double& x) {
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  if (s.empty() || ptr != s.data() + s.size()) return NumberStatus::NotANumber;
  if (ec == std::errc::result_out_of_range) {
    // from_chars reports both overflow and underflow to zero; a negative exponent means the latter.
    const std::size_t e = s.find_first_of("eE");
    return e != std::string_view::npos && e + 1 < s.size() && s[e + 1] == '-' ? NumberStatus::TooSmall
                                                                               : NumberStatus::TooLarge;
  }
  if (ec != std::errc()) return NumberStatus::NotANumber;
  if (!std::isfinite(x)) return NumberStatus::NotFinite;
  return NumberStatus::Ok;
}

// The message for a number that did not read, quoted as `q`.
std::string numberProblem(NumberStatus status, const std::string& q) {
  switch (status) {
    case NumberStatus::TooLarge:
      return "'" + q + "' is too large for a double-precision number (about 1.8e308 at most)";
    case NumberStatus::TooSmall:
      return "'" + q + "' is too small for a double-precision number (below about 4.9e-324); write 0";
    default:
      return "'" + q + "' is not a number";
  }
}

// ---- lexical layer --------------------------------------------------------------------------

std::string_view trim(std::string_view s) {
  const auto notSpace = [](char c) { return c != ' ' && c != '\t' && c != '\r' && c != '\n'; };
  while (!s.empty() && !notSpace(s.front())) s.remove_prefix(1);
  while (!s.empty() && !notSpace(s.back())) s.remove_suffix(1);
  return s;
}

struct Entry {
  std::string value;
  int line = 0;
};

struct Block {
  const BlockSchema* schema = nullptr;
  int line = 0;
  std::map<std::string, Entry, std::less<>> entries;
};

class Parser {
 public:
  Parser(std::string_view text, std::string source, const SceneLimits& limits)
      : text_(text), source_(std::move(source)), limits_(clamped(limits)) {}

  LoadedScene run() {
    splitBlocks();
    current_ = nullptr;
    if (!stopped_) buildScene();  // also after errors, to report every problem at once
    if (!errors_.empty()) {
      std::stable_sort(errors_.begin(), errors_.end(),
                       [](const SceneDiagnostic& a, const SceneDiagnostic& b) { return a.line < b.line; });
      if (droppedErrors_ > 0)
        errors_.push_back({source_, 0, "more than " + std::to_string(limits_.errors) +
                                           " errors; only the first " +
                                           std::to_string(limits_.errors) + " are listed"});
      throw SceneError(errors_);
    }
    if (droppedWarnings_ > 0)
      warnings_.push_back({source_, 0, std::to_string(droppedWarnings_) + " more warnings not listed"});
    return {std::move(scene_), std::move(warnings_)};
  }

 private:
  // -- diagnostics --
  // At most limits_.errors errors (and as many warnings) are kept; the rest are counted.
  void error(int line, std::string text) {
    if (errors_.size() >= limits_.errors) ++droppedErrors_;
    else errors_.push_back({source_, line, std::move(text)});
  }
  void warning(int line, std::string text) {
    if (warnings_.size() >= limits_.errors) ++droppedWarnings_;
    else warnings_.push_back({source_, line, std::move(text)});
  }

  static std::string where(const Block& b, std::string_view key) {
    return std::string(b.schema->name) + " " + std::string(key);
  }

  // -- pass 1: blocks and key/value lines --
  void splitBlocks() {
    if (text_.size() > limits_.bytes) {
      error(0, sizeProblem(std::to_string(text_.size()), limits_.bytes));
      stopped_ = true;
      return;
    }
    std::vector<std::string_view> blockNames;
    for (const BlockSchema& s : schemas()) blockNames.push_back(s.name);
    std::size_t bodyBlocks = 0, jointBlocks = 0, gustBlocks = 0;
    // A limit on blocks: the line that passes it ends pass 1, and the scene is not built.
    const auto overLimit = [&](std::size_t& counter, std::size_t limit, int lineNo, const char* what) {
      if (++counter <= limit) return false;
      error(lineNo, std::string("too many ") + what + " (the limit is " + std::to_string(limit) +
                        " in a scene)");
      stopped_ = true;
      return true;
    };
    const std::size_t maxToken = limits_.tokenLength;
    const auto tooLong = [maxToken](std::string_view token) { return token.size() > maxToken; };
    const auto lengthProblem = [maxToken](const std::string& what, std::string_view token) {
      return what + " is " + std::to_string(token.size()) + " characters long, more than the limit of " +
             std::to_string(maxToken);
    };
    int lineNo = 0;
    std::size_t pos = text_.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;  // a UTF-8 byte order mark
    while (pos <= text_.size()) {
      if (droppedErrors_ > 0) {  // too many errors: the rest of the file is not looked at
        stopped_ = true;
        break;
      }
      const std::size_t end = std::min(text_.find('\n', pos), text_.size());
      std::string_view line = text_.substr(pos, end - pos);
      pos = end + 1;
      ++lineNo;
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);  // CRLF line ends
      const auto control = std::find_if(line.begin(), line.end(), [](char c) {
        const auto u = static_cast<unsigned char>(c);
        return (u < 0x20 && c != '\t') || u == 0x7f;
      });
      if (control != line.end()) {
        const auto u = static_cast<unsigned char>(*control);
        error(lineNo, "control character " + hexByte(u) +
                          (u == '\r' ? " (carriage return)" : u == 0 ? " (NUL)" : "") + " at column " +
                          std::to_string(control - line.begin() + 1) + ": a scene file is text");
        continue;  // the line is dropped; the block goes on
      }
      if (const std::size_t hash = line.find('#'); hash != std::string_view::npos)
        line = line.substr(0, hash);
      line = trim(line);
      if (line.empty()) continue;
      const std::size_t colon = line.find(':');
      if (colon == std::string_view::npos) {
        const BlockSchema* schema = nullptr;
        for (const BlockSchema& s : schemas())
          if (s.name == line) schema = &s;
        if (!schema) {
          error(lineNo, tooLong(line) ? lengthProblem("the block name", line)
                                      : "unknown block '" + shown(line) + "'" +
                                            suggestion(line, blockNames, suggestionBudget_));
          current_ = nullptr;
          skipping_ = true;
          continue;
        }
        switch (schema->kind) {
          case BlockKind::Box:
          case BlockKind::Sphere:
          case BlockKind::Cylinder:
            ++explicitBodies_;
            [[fallthrough]];
          case BlockKind::Emitter:  // at least one body
            if (overLimit(bodyBlocks, limits_.bodies, lineNo, "bodies")) return;
            break;
          case BlockKind::BallAndSocketJoint:
          case BlockKind::HingeJoint:
          case BlockKind::FixedJoint:
            if (overLimit(jointBlocks, limits_.joints, lineNo, "joints")) return;
            break;
          case BlockKind::Gust:
            if (overLimit(gustBlocks, limits_.gusts, lineNo, "Gust blocks")) return;
            break;
          default:
            break;
        }
        blocks_.push_back({schema, lineNo, {}});
        current_ = &blocks_.back();
        skipping_ = false;
        continue;
      }
      const std::string_view key = trim(line.substr(0, colon));
      const std::string_view value = trim(line.substr(colon + 1));
      if (skipping_) continue;  // keys of an unknown block: already reported
      if (tooLong(key)) {
        error(lineNo, lengthProblem("the key", key));
        continue;
      }
      if (!current_) {
        error(lineNo, "key '" + shown(key) + "' before any block");
        continue;
      }
      const auto& keys = current_->schema->keys;
      if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
        error(lineNo, std::string(current_->schema->name) + ": unknown key '" + shown(key) +
                          "'" + suggestion(key, keys, suggestionBudget_));
        continue;
      }
      if (value.empty()) {
        error(lineNo, where(*current_, key) + ": missing value");
        continue;
      }
      if (tooLong(value)) {
        error(lineNo, where(*current_, key) + ": " + lengthProblem("the value", value));
        continue;
      }
      if (auto it = current_->entries.find(key); it != current_->entries.end()) {
        error(lineNo, where(*current_, key) + ": duplicate key (first given on line " +
                          std::to_string(it->second.line) + ")");
        continue;
      }
      current_->entries.emplace(std::string(key), Entry{std::string(value), lineNo});
    }
    // std::vector may have moved blocks; current_ is not used after this point.
    current_ = nullptr;
  }

  // -- value parsers; each reports its own error and returns empty on failure --
  std::optional<double> number(const Block& b, std::string_view key, const Entry& e) {
    double x = 0.0;
    const NumberStatus status = readNumber(e.value, x);
    if (status == NumberStatus::NotFinite) {
      error(e.line, where(b, key) + ": value must be finite, got '" + shown(e.value) + "'");
      return std::nullopt;
    }
    if (status != NumberStatus::Ok) {
      error(e.line, where(b, key) + ": " + numberProblem(status, shown(e.value)));
      return std::nullopt;
    }
    return x;
  }

  template <std::size_t N>
  std::optional<std::array<double, N>> tuple(const Block& b, std::string_view key, const Entry& e) {
    std::string_view s = trim(e.value);
    const char* shape = N == 3 ? "(x, y, z)" : "(w, x, y, z)";
    if (s.size() < 2 || s.front() != '(' || s.back() != ')') {
      error(e.line, where(b, key) + ": expected " + shape + ", got '" + shown(e.value) + "'");
      return std::nullopt;
    }
    s = s.substr(1, s.size() - 2);
    std::array<double, N> out{};
    std::size_t count = 0;
    while (true) {
      const std::size_t comma = s.find(',');
      const std::string_view item = trim(s.substr(0, comma));
      if (count == N) {
        count = N + 1;
        break;
      }
      const NumberStatus status = readNumber(item, out[count]);
      if (status == NumberStatus::NotFinite) {
        error(e.line, where(b, key) + ": components must be finite, got '" + shown(e.value) + "'");
        return std::nullopt;
      }
      if (status != NumberStatus::Ok) {
        error(e.line, where(b, key) + ": " + numberProblem(status, shown(item)) + " in " +
                          shown(e.value));
        return std::nullopt;
      }
      ++count;
      if (comma == std::string_view::npos) break;
      s = s.substr(comma + 1);
    }
    if (count != N) {
      error(e.line, where(b, key) + ": expected " + std::to_string(N) + " components " + shape +
                        ", got '" + shown(e.value) + "'");
      return std::nullopt;
    }
    return out;
  }

  std::optional<Vec3> vec3(const Block& b, std::string_view key, const Entry& e) {
    const auto t = tuple<3>(b, key, e);
    if (!t) return std::nullopt;
    return Vec3((*t)[0], (*t)[1], (*t)[2]);
  }

  std::optional<bool> flag(const Block& b, std::string_view key, const Entry& e) {
    std::string v = e.value;
    std::transform(v.begin(), v.end(), v.begin(), [](unsigned char c) { return std::tolower(c); });
    if (v == "true" || v == "yes" || v == "on" || v == "1") return true;
    if (v == "false" || v == "no" || v == "off" || v == "0") return false;
    error(e.line, where(b, key) + ": expected true or false, got '" + shown(e.value) + "'");
    return std::nullopt;
  }

  // Looks up an optional key; calls `parse` on it when present.
  template <typename F>
  auto get(const Block& b, std::string_view key, F parse)
      -> std::optional<typename std::invoke_result_t<F, const Block&, std::string_view,
                                                     const Entry&>::value_type> {
    const auto it = b.entries.find(key);
    if (it == b.entries.end()) return std::nullopt;
    return parse(b, key, it->second);
  }

  std::optional<double> getNumber(const Block& b, std::string_view key) {
    return get(b, key, [this](const Block& bb, std::string_view k, const Entry& e) {
      return number(bb, k, e);
    });
  }
  std::optional<Vec3> getVec3(const Block& b, std::string_view key) {
    return get(b, key, [this](const Block& bb, std::string_view k, const Entry& e) {
      return vec3(bb, k, e);
    });
  }
  std::optional<bool> getFlag(const Block& b, std::string_view key) {
    return get(b, key, [this](const Block& bb, std::string_view k, const Entry& e) {
      return flag(bb, k, e);
    });
  }
  const Entry* entry(const Block& b, std::string_view key) const {
    const auto it = b.entries.find(key);
    return it == b.entries.end() ? nullptr : &it->second;
  }

  // A required number > 0 (sizes, densities, masses).
  std::optional<double> positive(const Block& b, std::string_view key, bool required = true) {
    const Entry* e = entry(b, key);
    if (!e) {
      if (required) error(b.line, std::string(b.schema->name) + ": missing required key '" +
                                      std::string(key) + "'");
      return std::nullopt;
    }
    const auto x = number(b, key, *e);
    if (x && !(*x > 0.0)) {
      error(e->line, where(b, key) + ": must be > 0, got " + shown(e->value));
      return std::nullopt;
    }
    return x;
  }

  // -- pass 2: build the scene --
  void buildScene() {
    scene_.source = source_;
    int worldLine = 0, cameraLine = 0;
    for (const Block& b : blocks_) {
      switch (b.schema->kind) {
        case BlockKind::World:
          if (worldLine) {
            error(b.line, "World: a scene has at most one World block (first on line " +
                              std::to_string(worldLine) + ")");
            break;
          }
          worldLine = b.line;
          buildWorld(b);
          break;
        case BlockKind::Gust:
          break;  // after the World block, whose order in the file does not matter
        case BlockKind::Camera:
          if (cameraLine) {
            error(b.line, "Camera: a scene has at most one Camera block (first on line " +
                              std::to_string(cameraLine) + ")");
            break;
          }
          cameraLine = b.line;
          buildCamera(b);
          break;
        case BlockKind::Box:
        case BlockKind::Sphere:
        case BlockKind::Cylinder:
          if (auto body = buildBody(b, b.schema->kind, b.schema->name)) {
            registerName(b.schema->name, body->name, entry(b, "Name")->line);
            scene_.bodies.push_back(std::move(*body));
          }
          break;
        case BlockKind::Emitter:
          buildEmitter(b);
          break;
        case BlockKind::BallAndSocketJoint:
        case BlockKind::HingeJoint:
        case BlockKind::FixedJoint:
          break;  // after all bodies, so joints may name bodies defined later
      }
    }
    for (const Block& b : blocks_)
      if (b.schema->kind == BlockKind::Gust) buildGust(b);
    for (const Block& b : blocks_) {
      const BlockKind k = b.schema->kind;
      if (k == BlockKind::BallAndSocketJoint || k == BlockKind::HingeJoint ||
          k == BlockKind::FixedJoint)
        buildJoint(b);
    }
  }

  // One of `options` (exact spelling); reports an error with a suggestion otherwise.
  std::optional<std::size_t> choice(const Block& b, std::string_view key,
                                    const std::vector<std::string_view>& options) {
    const Entry* e = entry(b, key);
    if (!e) return std::nullopt;
    for (std::size_t i = 0; i < options.size(); ++i)
      if (e->value == options[i]) return i;
    std::string list;
    for (std::size_t i = 0; i < options.size(); ++i)
      list += (i == 0 ? "" : i + 1 == options.size() ? " or " : ", ") + std::string(options[i]);
    error(e->line, where(b, key) + ": expected " + list + ", got '" + shown(e->value) + "'" +
                       suggestion(e->value, options, suggestionBudget_));
    return std::nullopt;
  }

  // Keys that only make sense together with another key's value: `needs` names it.
  void requireContext(const Block& b, std::initializer_list<std::string_view> keys, bool ok,
                      const std::string& needs) {
    for (std::string_view k : keys)
      if (const Entry* e = entry(b, k); e && !ok)
        error(e->line, where(b, k) + ": needs " + needs);
  }

  std::optional<double> nonNegative(const Block& b, std::string_view key) {
    const Entry* e = entry(b, key);
    if (!e) return std::nullopt;
    const auto x = number(b, key, *e);
    if (x && *x < 0.0) {
      error(e->line, where(b, key) + ": must be >= 0, got " + shown(e->value));
      return std::nullopt;
    }
    return x;
  }

  void buildWorld(const Block& b) {
    WorldSpec& w = scene_.world;
    if (auto g = getVec3(b, "Gravity")) w.gravity = *g;

    // Fluid.
    const auto fluid = choice(b, "Fluid", {"Air", "Water", "Custom", "ISA"});
    const bool custom = fluid == 2u, isa = fluid == 3u;
    if (fluid == 0u) w.fluid = Fluid::air();
    if (fluid == 1u) w.fluid = Fluid::water();
    requireContext(b, {"FluidDensity", "FluidViscosity"}, custom, "'Fluid: Custom'");
    requireContext(b, {"Altitude"}, isa, "'Fluid: ISA'");
    if (custom) {
      const auto rho = positive(b, "FluidDensity"), mu = positive(b, "FluidViscosity");
      if (rho) w.fluid.density = *rho;
      if (mu) w.fluid.viscosity = *mu;
    }
    if (isa) {
      const double altitude = getNumber(b, "Altitude").value_or(0.0);
      if (altitude < -500.0 || altitude > 20000.0)
        error(entry(b, "Altitude")->line, "World Altitude: must be in [-500, 20000] m");
      else
        w.fluid = Fluid::standardAtmosphere(altitude);
    }
    if (const auto law = choice(b, "DragLaw", {"Seed", "Standard"}))
      w.dragLaw = *law == 0 ? DragLaw::Seed : DragLaw::Standard;

    // Ground.
    const std::optional<bool> ground = getFlag(b, "Ground");
    requireContext(b, {"GroundHeight", "GroundFriction", "GroundRestitution"}, ground.value_or(false),
                   "'Ground: true'");
    if (ground.value_or(false)) {
      GroundDesc g;
      if (auto h = getNumber(b, "GroundHeight")) g.height = *h;
      if (auto mu = nonNegative(b, "GroundFriction")) g.friction = *mu;
      if (auto r = nonNegative(b, "GroundRestitution")) {
        if (*r > 1.0)
          error(entry(b, "GroundRestitution")->line, "World GroundRestitution: must be in [0, 1], got " +
                                                         shown(entry(b, "GroundRestitution")->value));
        g.restitution = *r;
      }
      w.ground = g;
    }

    // Wind: mean, shear profile, turbulence.
    if (auto v = getVec3(b, "Wind")) w.wind.velocity = *v;
    WindShear& shear = w.wind.shear;
    shear.groundHeight = w.ground ? w.ground->height : 0.0;
    const auto profile = choice(b, "WindProfile", {"Uniform", "PowerLaw", "Log"});
    if (profile == 1u) shear.profile = WindShear::Profile::PowerLaw;
    if (profile == 2u) shear.profile = WindShear::Profile::Log;
    const bool sheared = profile.value_or(0) != 0;
    requireContext(b, {"WindReferenceHeight"}, sheared, "'WindProfile: PowerLaw' or 'Log'");
    requireContext(b, {"WindExponent"}, profile == 1u, "'WindProfile: PowerLaw'");
    requireContext(b, {"WindRoughness"}, profile == 2u, "'WindProfile: Log'");
    if (auto h = positive(b, "WindReferenceHeight", false)) shear.referenceHeight = *h;
    if (auto x = nonNegative(b, "WindExponent")) shear.exponent = *x;
    if (auto z0 = positive(b, "WindRoughness", false)) shear.roughness = *z0;
    if (profile == 2u && shear.roughness >= shear.referenceHeight)
      error(b.line, "World: WindRoughness must be below WindReferenceHeight");

    const bool turbulent = entry(b, "TurbulenceIntensity") != nullptr;
    requireContext(b, {"TurbulenceLength", "TurbulenceSpeed", "TurbulenceSeed"}, turbulent,
                   "'TurbulenceIntensity'");
    if (turbulent) {
      TurbulenceSettings t;
      if (auto sigma = positive(b, "TurbulenceIntensity")) t.intensity = *sigma;
      if (auto l = positive(b, "TurbulenceLength", false)) t.lengthScale = *l;
      if (auto u = positive(b, "TurbulenceSpeed", false)) t.convectionSpeed = *u;
      if (const Entry* e = entry(b, "TurbulenceSeed")) {
        const auto seed = number(b, "TurbulenceSeed", *e);
        if (seed && (*seed < 0.0 || *seed != std::floor(*seed) || *seed > 9007199254740992.0))
          error(e->line, "World TurbulenceSeed: must be a whole number >= 0");
        else if (seed)
          t.seed = static_cast<std::uint64_t>(*seed);
      }
      w.wind.turbulence = t;
    }
  }

  void buildGust(const Block& b) {
    Gust g;
    const Entry* amplitude = entry(b, "Amplitude");
    if (!amplitude) error(b.line, "Gust: missing required key 'Amplitude'");
    else if (auto a = vec3(b, "Amplitude", *amplitude)) g.amplitude = *a;
    if (auto t0 = getNumber(b, "Start")) g.start = *t0;
    if (auto d = positive(b, "Duration", false)) g.duration = *d;
    scene_.world.wind.gusts.push_back(g);
  }

  // Records the name of the body about to be appended to scene_.bodies.
  void registerName(std::string_view type, const std::string& name, int line) {
    if (auto it = bodyNames_.find(name); it != bodyNames_.end())
      error(line, std::string(type) + " Name: duplicate body name '" + name + "' (first on line " +
                      std::to_string(it->second.line) + ")");
    else
      bodyNames_.emplace(name, NamedBody{line, scene_.bodies.size()});
  }

  // A name (of a body or joint) within the name length limit, less `reserved` characters that will
  // be appended to it; reports it otherwise.
  bool nameFits(const Block& b, const Entry& e, std::size_t reserved = 0) {
    if (e.value.size() + reserved <= limits_.nameLength) return true;
    error(e.line, where(b, "Name") + ": '" + shown(e.value) + "' is longer than the limit of " +
                      std::to_string(limits_.nameLength > reserved ? limits_.nameLength - reserved : 0) +
                      " characters" +
                      (reserved ? " (the copies' names add '_' and up to 6 digits to it)" : ""));
    return false;
  }

  // A body of shape `shapeKind` from the keys of block `b` (a body block or an Emitter);
  // `typeName` prefixes messages. Empty when the block has no Name.
  std::optional<BodySpec> buildBody(const Block& b, BlockKind shapeKind, std::string_view typeName) {
    BodySpec body;
    body.sourceLine = b.line;
    const std::string typeString(typeName);
    const char* type = typeString.c_str();
    const Entry* name = entry(b, "Name");
    if (!name) {
      error(b.line, std::string(b.schema->name) + ": missing required key 'Name'");
      return std::nullopt;
    }
    if (!nameFits(b, *name)) return std::nullopt;
    body.name = name->value;

    // Shape, placed in the reference frame by the 3ds max pivot conventions.
    Shape& shape = body.shape;
    bool shapeOk = true;
    switch (shapeKind) {
      case BlockKind::Box: {
        const auto w = positive(b, "Width"), l = positive(b, "Length"), h = positive(b, "Height");
        shapeOk = w && l && h;
        if (shapeOk) {
          shape.type = ShapeType::Box;
          shape.size = Vec3(*w, *l, *h);
          shape.center = Vec3(0.0, 0.0, 0.5 * *h);
        }
        break;
      }
      case BlockKind::Sphere: {
        const auto r = positive(b, "Radius");
        shapeOk = r.has_value();
        if (shapeOk) {
          shape.type = ShapeType::Sphere;
          shape.radius = *r;
        }
        break;
      }
      case BlockKind::Cylinder: {
        const auto r = positive(b, "Radius"), h = positive(b, "Height");
        shapeOk = r && h;
        if (shapeOk) {
          shape.type = ShapeType::Cylinder;
          shape.radius = *r;
          shape.length = *h;
          shape.center = Vec3(0.0, 0.0, 0.5 * *h);
        }
        break;
      }
      default:
        break;
    }

    // Mass: Density (kg/m^3) or Mass (kg); static bodies need neither.
    body.isStatic = getFlag(b, "Static").value_or(false);
    const Entry* density = entry(b, "Density");
    const Entry* mass = entry(b, "Mass");
    if (density && mass) {
      error(mass->line, std::string(type) + ": give Density or Mass, not both");
    } else if (!body.isStatic && !density && !mass) {
      error(b.line, std::string(type) + ": missing required key 'Density' (or 'Mass')");
    } else if (density) {
      if (auto rho = positive(b, "Density"); rho && shapeOk) body.mass = *rho * shapeVolume(shape);
    } else if (mass) {
      if (auto m = positive(b, "Mass")) body.mass = *m;
    }
    if (shapeOk) {
      body.inertia = shapeCentroidalInertia(shape, body.mass);
      // Each number is finite, but the products of extreme ones may not be: a body the backends
      // could not integrate. Static bodies keep the default mass, so their inertia is checked too.
      const bool massOk = std::isfinite(body.mass) && body.mass > 0.0;
      const bool inertiaOk = body.inertia.allFinite() && body.inertia.diagonal().minCoeff() > 0.0;
      if (!massOk || !inertiaOk)
        error(b.line, std::string(type) + ": the " + (massOk ? "inertia" : "mass") + " from these sizes" +
                          (density ? " and Density" : mass ? " and Mass" : "") +
                          " is not a finite number > 0 (too large or too small)");
    }

    if (auto p = getVec3(b, "Position")) body.position = *p;
    if (const Entry* e = entry(b, "Rotation")) {
      if (auto q = tuple<4>(b, "Rotation", *e)) {
        const Quat rot((*q)[0], (*q)[1], (*q)[2], (*q)[3]);
        const double norm = rot.norm();
        if (!(norm > 1e-12)) {
          error(e->line, std::string(type) + " Rotation: zero quaternion has no rotation");
        } else if (!std::isfinite(norm)) {
          error(e->line, std::string(type) + " Rotation: components too large to normalise");
        } else {
          if (std::abs(norm - 1.0) > 1e-3)
            warning(e->line, std::string(type) + " Rotation: length " + std::to_string(norm) +
                                 " is far from 1; normalised");
          body.orientation = unitLength(rot);
        }
      }
    }
    body.comOffset = shape.center;
    if (auto c = getVec3(b, "CGOffset")) body.comOffset = *c;
    if (auto v = getVec3(b, "LinearVelocity")) body.linearVelocity = *v;
    if (auto v = getVec3(b, "AngularVelocity")) body.angularVelocity = *v;
    if (const Entry* e = entry(b, "Color")) {
      if (auto c = vec3(b, "Color", *e)) {
        if (c->minCoeff() < 0.0 || c->maxCoeff() > 1.0)
          error(e->line, std::string(type) + " Color: components must be in [0, 1]");
        body.color = *c;
      }
    }

    buildAero(b, body, shapeKind);
    return body;
  }

  void buildAero(const Block& b, BodySpec& body, BlockKind shape) {
    const std::string type(b.schema->name);
    AeroSpec& aero = body.aero;
    if (const auto kind = choice(b, "AeroPrimitive", {"None", "Sphere", "FlatPlate", "Cylinder"})) {
      const AeroKind kinds[] = {AeroKind::None, AeroKind::Sphere, AeroKind::FlatPlate,
                                AeroKind::Cylinder};
      aero.kind = kinds[*kind];
      const int line = entry(b, "AeroPrimitive")->line;
      if (aero.kind == AeroKind::Sphere && shape != BlockKind::Sphere)
        error(line, type + " AeroPrimitive: Sphere needs a Sphere body");
      if (aero.kind == AeroKind::FlatPlate && shape != BlockKind::Box)
        error(line, type + " AeroPrimitive: FlatPlate needs a Box body");
      if (aero.kind == AeroKind::Cylinder && shape == BlockKind::Box)
        error(line, type + " AeroPrimitive: Cylinder needs a Cylinder or Sphere body");
    }
    const bool bluff = aero.kind == AeroKind::Sphere || aero.kind == AeroKind::Cylinder;
    const bool plate = aero.kind == AeroKind::FlatPlate;
    requireContext(b, {"DragCoefficient", "DragLaw", "Magnus", "AeroRadius"}, bluff,
                   "'AeroPrimitive: Sphere' or 'Cylinder'");
    requireContext(b, {"AeroLength"}, aero.kind == AeroKind::Cylinder, "'AeroPrimitive: Cylinder'");
    requireContext(b, {"ZeroLiftDrag", "OswaldEfficiency", "LiftSlope", "StallAngle", "AeroSize"},
                   plate, "'AeroPrimitive: FlatPlate'");
    requireContext(b, {"AeroCenter"}, aero.kind != AeroKind::None, "an AeroPrimitive");
    if (body.isStatic && aero.kind != AeroKind::None)
      error(b.line, type + ": a Static body cannot have an AeroPrimitive");

    if (auto cd = positive(b, "DragCoefficient", false)) aero.dragCoefficient = *cd;
    if (const auto law = choice(b, "DragLaw", {"Seed", "Standard"}))
      aero.dragLaw = *law == 0 ? DragLaw::Seed : DragLaw::Standard;
    if (auto magnus = getFlag(b, "Magnus")) aero.magnus = *magnus;
    if (auto cd0 = nonNegative(b, "ZeroLiftDrag")) aero.zeroLiftDrag = *cd0;
    if (auto e = positive(b, "OswaldEfficiency", false)) aero.oswald = *e;
    if (auto slope = positive(b, "LiftSlope", false)) aero.liftSlope = *slope;
    if (auto stall = positive(b, "StallAngle", false)) {
      if (*stall >= 90.0)
        error(entry(b, "StallAngle")->line, type + " StallAngle: must be in (0, 90) degrees");
      aero.stallAngle = *stall * std::numbers::pi / 180.0;
    }
    if (auto r = positive(b, "AeroRadius", false)) aero.radius = *r;
    if (auto l = positive(b, "AeroLength", false)) aero.length = *l;
    if (const Entry* e = entry(b, "AeroSize")) {
      if (auto size = vec3(b, "AeroSize", *e)) {
        if (!(size->minCoeff() > 0.0))
          error(e->line, type + " AeroSize: components must be > 0");
        aero.size = *size;
      }
    }
    if (auto c = getVec3(b, "AeroCenter")) aero.center = *c;
  }

  void buildCamera(const Block& b) {
    CameraSpec camera;
    const Entry* eye = entry(b, "Eye");
    const Entry* target = entry(b, "Target");
    if (!eye) error(b.line, "Camera: missing required key 'Eye'");
    if (!target) error(b.line, "Camera: missing required key 'Target'");
    const auto e = eye ? vec3(b, "Eye", *eye) : std::nullopt;
    const auto t = target ? vec3(b, "Target", *target) : std::nullopt;
    if (auto fov = positive(b, "FieldOfView", false)) {
      if (*fov >= 180.0) error(entry(b, "FieldOfView")->line, "Camera FieldOfView: must be in (0, 180) degrees");
      camera.fovYDegrees = *fov;
    }
    if (!e || !t) return;
    if ((*e - *t).norm() < 1e-9) {
      error(b.line, "Camera: Eye and Target must differ");
      return;
    }
    if (!std::isfinite((*e - *t).norm())) {
      error(b.line, "Camera: Eye and Target are too far apart");
      return;
    }
    camera.eye = *e;
    camera.target = *t;
    scene_.camera = camera;
  }

  // The longest suffix an Emitter adds to its Name: '_' and the index of the last copy.
  static constexpr std::size_t kEmitterSuffixLength = 1 + std::char_traits<char>::length("999999");
  static_assert(kMaxSceneBodies <= 1'000'000, "copy indices have at most 6 digits");

  // Emitter: `Count` copies of one body on a grid or at seeded random positions, named
  // Name_0, Name_1, ...; Position is the grid's first point or the random box's lowest corner.
  void buildEmitter(const Block& b) {
    const auto shape = choice(b, "Shape", {"Box", "Sphere", "Cylinder"});
    if (!entry(b, "Shape")) error(b.line, "Emitter: missing required key 'Shape'");
    if (!shape) return;
    const BlockKind kinds[] = {BlockKind::Box, BlockKind::Sphere, BlockKind::Cylinder};
    const BlockKind kind = kinds[*shape];
    // Keys of the other shapes do not belong here.
    const std::vector<std::vector<std::string_view>> sizeKeys = {
        {"Width", "Length", "Height"}, {"Radius"}, {"Radius", "Height"}};
    for (std::string_view k : {"Radius", "Width", "Length", "Height"}) {
      const auto& own = sizeKeys[*shape];
      if (std::find(own.begin(), own.end(), k) == own.end())
        requireContext(b, {k}, false, "another Shape");
    }
    const auto pattern = choice(b, "Pattern", {"Grid", "Random"});
    const bool grid = pattern.value_or(0) == 0;
    requireContext(b, {"GridSize", "Spacing"}, grid, "'Pattern: Grid'");
    requireContext(b, {"Extent", "Seed", "RandomRotation"}, !grid, "'Pattern: Random'");

    const auto maxBodies = static_cast<double>(limits_.bodies);
    const std::string maxCount = std::to_string(limits_.bodies);
    std::size_t count = 0;
    std::array<long, 3> cells{1, 1, 1};
    if (grid) {
      const Entry* e = entry(b, "GridSize");
      if (!e) {
        error(b.line, "Emitter: missing required key 'GridSize'");
        return;
      }
      const auto g = vec3(b, "GridSize", *e);
      if (!g) return;
      for (int i = 0; i < 3; ++i) {
        if ((*g)[i] < 1.0 || (*g)[i] != std::floor((*g)[i])) {
          error(e->line, "Emitter GridSize: components must be whole numbers >= 1");
          return;
        }
        if ((*g)[i] > maxBodies) {  // and so within a long
          error(e->line, "Emitter GridSize: " + shown(e->value) + " is more than the limit of " +
                             maxCount + " bodies in a scene");
          return;
        }
        cells[i] = static_cast<long>((*g)[i]);
      }
      const double total = double(cells[0]) * double(cells[1]) * double(cells[2]);
      if (total > maxBodies) {
        error(e->line, "Emitter GridSize: " + std::to_string(cells[0]) + " x " +
                           std::to_string(cells[1]) + " x " + std::to_string(cells[2]) +
                           " bodies, more than the limit of " + maxCount + " bodies in a scene");
        return;
      }
      count = static_cast<std::size_t>(total);
      if (const Entry* c = entry(b, "Count")) {
        const auto n = number(b, "Count", *c);
        if (n && *n != total)
          error(c->line, "Emitter Count: " + shown(c->value) + " does not match GridSize (" +
                             std::to_string(count) + " bodies)");
      }
    } else {
      const Entry* c = entry(b, "Count");
      if (!c) {
        error(b.line, "Emitter: missing required key 'Count'");
        return;
      }
      const auto n = number(b, "Count", *c);
      if (!n) return;
      if (*n < 1.0 || *n != std::floor(*n) || *n > maxBodies) {
        error(c->line, "Emitter Count: must be a whole number in [1, " + maxCount + "]");
        return;
      }
      count = static_cast<std::size_t>(*n);
      if (!entry(b, "Extent")) error(b.line, "Emitter: missing required key 'Extent'");
    }
    Vec3 spacing = Vec3::Ones();
    if (grid) {
      if (!entry(b, "Spacing")) error(b.line, "Emitter: missing required key 'Spacing'");
      else if (auto sp = getVec3(b, "Spacing")) spacing = *sp;
    }
    Vec3 extent = Vec3::Zero();
    if (auto ex = getVec3(b, "Extent")) {
      if (ex->minCoeff() < 0.0) error(entry(b, "Extent")->line, "Emitter Extent: components must be >= 0");
      extent = *ex;
    }
    std::uint64_t seed = 1;
    if (const Entry* e = entry(b, "Seed")) {
      const auto x = number(b, "Seed", *e);
      if (x && (*x < 0.0 || *x != std::floor(*x) || *x > 9007199254740992.0))
        error(e->line, "Emitter Seed: must be a whole number >= 0");
      else if (x)
        seed = static_cast<std::uint64_t>(*x);
    }
    const bool randomRotation = getFlag(b, "RandomRotation").value_or(false);

    // The whole scene's bodies, before a single copy is made.
    const std::size_t others = explicitBodies_ + emittedBodies_;
    if (others + count > limits_.bodies) {
      const Entry* c = entry(b, grid ? "GridSize" : "Count");
      error(c ? c->line : b.line,
            "Emitter: " + std::to_string(count) + " bodies and the scene's other " +
                std::to_string(others) + " are more than the limit of " + maxCount +
                " bodies in a scene");
      return;
    }
    emittedBodies_ += count;
    if (const Entry* name = entry(b, "Name"); name && !nameFits(b, *name, kEmitterSuffixLength)) return;

    auto prototype = buildBody(b, kind, "Emitter");
    if (!prototype) return;
    const int nameLine = entry(b, "Name")->line;
    // Deterministic uniform numbers in [0, 1) from (seed, index), independent of the library.
    std::uint64_t state = seed * 0x9e3779b97f4a7c15ull + 0x632be59bd9b4e019ull;
    const auto uniform = [&state] {
      std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
      return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
    };
    const Vec3 origin = prototype->position;
    scene_.bodies.reserve(scene_.bodies.size() + count);
    for (std::size_t i = 0; i < count; ++i) {
      BodySpec body = *prototype;
      body.name = prototype->name + "_" + std::to_string(i);
      if (grid) {
        const long ix = long(i) % cells[0], iy = (long(i) / cells[0]) % cells[1],
                   iz = long(i) / (cells[0] * cells[1]);
        body.position = origin + Vec3(ix * spacing.x(), iy * spacing.y(), iz * spacing.z());
      } else {
        const Vec3 u(uniform(), uniform(), uniform());
        body.position = origin + extent.cwiseProduct(u);
        if (randomRotation) {
          // Uniform random rotation (Shoemake's method).
          const double u1 = uniform(), u2 = 2.0 * std::numbers::pi * uniform(),
                       u3 = 2.0 * std::numbers::pi * uniform();
          const double a = std::sqrt(1.0 - u1), c = std::sqrt(u1);
          body.orientation = Quat(c * std::cos(u3), a * std::sin(u2), a * std::cos(u2), c * std::sin(u3));
        }
      }
      if (!body.position.allFinite()) {
        error(b.line, "Emitter: the position of " + body.name +
                          " overflows (Position, Spacing or Extent too large)");
        return;
      }
      registerName("Emitter", body.name, nameLine);
      scene_.bodies.push_back(std::move(body));
    }
  }

  void buildJoint(const Block& b) {
    const std::string type(b.schema->name);
    JointSpec joint;
    joint.sourceLine = b.line;
    joint.type = b.schema->kind == BlockKind::HingeJoint   ? JointType::Hinge
                 : b.schema->kind == BlockKind::FixedJoint ? JointType::Fixed
                                                           : JointType::BallAndSocket;
    if (const Entry* e = entry(b, "Name"); e && nameFits(b, *e)) joint.name = e->value;
    const auto bodyRef = [&](std::string_view key, bool required) -> std::optional<std::size_t> {
      const Entry* e = entry(b, key);
      if (!e) {
        if (required) error(b.line, type + ": missing required key '" + std::string(key) + "'");
        return std::nullopt;
      }
      // bodyNames_, not Scene::findBody: a linear search per joint is quadratic in big scenes.
      const auto it = bodyNames_.find(e->value);
      if (it == bodyNames_.end()) {
        // Joints come after all bodies: the list of names is made once, and only while errors
        // are still being listed.
        std::string hint;
        if (errors_.size() < limits_.errors) {
          if (bodyNameList_.empty())
            for (const BodySpec& body : scene_.bodies) bodyNameList_.push_back(body.name);
          hint = suggestion(e->value, bodyNameList_, suggestionBudget_);
        }
        error(e->line, type + " " + std::string(key) + ": no body named '" + shown(e->value) + "'" + hint);
        return std::nullopt;
      }
      return it->second.index;
    };
    const auto body1 = bodyRef("RigidBody1", true);
    const auto body2 = bodyRef("RigidBody2", false);
    bool ok = body1 && !(entry(b, "RigidBody2") && !body2);
    if (joint.type != JointType::Fixed) {
      const Entry* anchor = entry(b, "WorldLocation");
      if (!anchor) error(b.line, type + ": missing required key 'WorldLocation'");
      const auto location = anchor ? vec3(b, "WorldLocation", *anchor) : std::nullopt;
      ok = ok && location;
      if (location) joint.anchor = *location;
    }
    if (joint.type == JointType::Hinge) {
      const Entry* axis = entry(b, "WorldAxis");
      if (!axis) error(b.line, type + ": missing required key 'WorldAxis'");
      const auto a = axis ? vec3(b, "WorldAxis", *axis) : std::nullopt;
      if (a && !(a->norm() > 1e-12)) {
        error(axis->line, type + " WorldAxis: must not be zero");
        ok = false;
      } else if (a && !std::isfinite(a->norm())) {
        error(axis->line, type + " WorldAxis: components too large to normalise");
        ok = false;
      } else if (a) {
        joint.axis = unitLength(*a);
      }
      ok = ok && a;
      const auto lower = getNumber(b, "LowerLimit"), upper = getNumber(b, "UpperLimit");
      if (lower.has_value() != upper.has_value()) {
        error(b.line, type + ": give both LowerLimit and UpperLimit, or neither");
        ok = false;
      } else if (lower && upper) {
        if (*lower < -180.0 || *upper > 180.0 || *lower > *upper) {
          error(entry(b, "LowerLimit")->line,
                type + " LowerLimit: limits must satisfy -180 <= LowerLimit <= UpperLimit <= 180 "
                       "degrees");
          ok = false;
        }
        // The file gives RigidBody1's angle relative to RigidBody2 (or the world); the backend
        // measures RigidBody2 relative to RigidBody1, the opposite sign.
        const double deg = std::numbers::pi / 180.0;
        joint.limits = HingeLimits{-*upper * deg, -*lower * deg};
      }
    }
    if (!ok) return;
    if (body2 && *body1 == *body2) {
      error(entry(b, "RigidBody2")->line, type + ": RigidBody1 and RigidBody2 are the same body");
      return;
    }
    const bool static1 = scene_.bodies[*body1].isStatic;
    if (static1 && (!body2 || scene_.bodies[*body2].isStatic)) {
      error(b.line, type + ": needs at least one non-static body");
      return;
    }
    joint.body1 = *body1;
    joint.body2 = body2;
    scene_.joints.push_back(joint);
  }

  std::string_view text_;
  std::string source_;
  SceneLimits limits_;
  std::vector<Block> blocks_;
  Block* current_ = nullptr;
  bool skipping_ = false;
  bool stopped_ = false;             // pass 1 gave up (a limit): pass 2 does not run
  std::size_t droppedErrors_ = 0;    // errors past limits_.errors
  std::size_t droppedWarnings_ = 0;  // warnings past limits_.errors
  std::size_t explicitBodies_ = 0;   // Box, Sphere and Cylinder blocks
  std::size_t emittedBodies_ = 0;    // bodies made by the Emitter blocks built so far
  Scene scene_;
  struct NamedBody {
    int line;           // of the Name key
    std::size_t index;  // into scene_.bodies
  };
  std::map<std::string, NamedBody, std::less<>> bodyNames_;
  std::vector<std::string_view> bodyNameList_;  // of scene_.bodies, for suggestions
  std::size_t suggestionBudget_ = kSuggestionBudget;
  std::vector<SceneDiagnostic> errors_;
  std::vector<SceneDiagnostic> warnings_;
};

}  // namespace

SceneError::SceneError(std::vector<SceneDiagnostic> errors)
    : std::runtime_error(joinDiagnostics(errors)), errors_(std::move(errors)) {}

LoadedScene parseScene(std::string_view text, const std::string& sourceName,
                       const SceneLimits& limits) {
  return Parser(text, sourceName, limits).run();
}

LoadedScene loadSceneFile(const std::string& path, const SceneLimits& limits) {
  const std::size_t maxBytes = clamped(limits).bytes;
  const auto tooLarge = [&path, maxBytes](const std::string& size) {
    return SceneError({{path, 0, sizeProblem(size, maxBytes)}});
  };
  std::error_code ec;
  if (std::filesystem::is_regular_file(path, ec)) {
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (!ec && size > maxBytes) throw tooLarge(std::to_string(size));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError({{path, 0, "cannot open the scene file"}});
  // Read no more than one chunk past the limit, whatever the file is (a pipe has no size).
  std::string text;
  std::array<char, 1 << 16> chunk;
  while (text.size() <= maxBytes) {
    in.read(chunk.data(), chunk.size());
    const std::streamsize n = in.gcount();
    if (n <= 0) break;
    text.append(chunk.data(), static_cast<std::size_t>(n));
  }
  if (in.bad()) throw SceneError({{path, 0, "cannot read the scene file"}});
  if (text.size() > maxBytes) throw tooLarge("over " + std::to_string(maxBytes));
  return parseScene(text, path, limits);
}

std::vector<SceneKeyInfo> acceptedSceneKeys() {
  std::vector<SceneKeyInfo> out;
  for (const BlockSchema& s : schemas())
    for (std::string_view k : s.keys) out.push_back({s.name, k});
  return out;
}

}  // namespace gale
