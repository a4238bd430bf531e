#include "gale/loaders/wind_grid.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <vector>

#include "bounded_file.h"

namespace gale {

namespace {

// The file's lines one at a time, with the 1-based number of the current one; comments (from
// '#') and surrounding blanks removed.
class Lines {
 public:
  explicit Lines(std::string_view text) : text_(text) {}
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    std::size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    line = text_.substr(pos_, end - pos_);
    pos_ = end + 1;
    ++number_;
    if (std::size_t hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string_view::npos) {
      line = {};
      return true;
    }
    line = line.substr(first, line.find_last_not_of(" \t\r") - first + 1);
    return true;
  }
  int number() const { return number_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int number_ = 0;
};

class Reader {
 public:
  Reader(std::string_view text, const std::string& source) : lines_(text), source_(source) {}

  WindGrid read() {
    std::string_view line;
    std::optional<Vec3> origin, spacing;
    std::optional<std::array<std::int64_t, 3>> counts;
    std::optional<std::vector<double>> times;
    bool values = false;
    while (!values && lines_.next(line)) {
      if (line.empty()) continue;
      const std::size_t colon = line.find(':');
      if (colon == std::string_view::npos) fail("expected 'Key: value' (Origin, Spacing, Counts, Times, Values)");
      const std::string_view key = line.substr(0, colon);
      std::string_view value = line.substr(colon + 1);
      value.remove_prefix(std::min(value.find_first_not_of(" \t"), value.size()));
      const auto once = [&](bool given) {
        if (given) fail(std::string(key) + ": given twice");
      };
      if (key == "Origin") {
        once(origin.has_value());
        origin = vector(key, value);
      } else if (key == "Spacing") {
        once(spacing.has_value());
        spacing = vector(key, value);
        for (int a = 0; a < 3; ++a)
          if (!((*spacing)[a] > 0.0)) fail("Spacing: every component must be > 0");
      } else if (key == "Counts") {
        once(counts.has_value());
        counts = integers(key, value);
      } else if (key == "Times") {
        once(times.has_value());
        times = timeList(value);
      } else if (key == "Values") {
        if (!value.empty()) fail("Values: the values start on the next line");
        values = true;
      } else {
        fail("unknown key '" + std::string(key) + "' (Origin, Spacing, Counts, Times, Values)");
      }
    }
    if (!values) fail("missing 'Values:' line");
    if (!origin) fail("missing 'Origin:' before Values");
    if (!spacing) fail("missing 'Spacing:' before Values");
    if (!counts) fail("missing 'Counts:' before Values");
    WindGrid g;
    g.origin = *origin;
    g.spacing = *spacing;
    g.counts = *counts;
    g.times = times ? *times : std::vector<double>{0.0};
    // The size, before anything is allocated for it.
    std::int64_t nodes = static_cast<std::int64_t>(g.times.size());
    for (int a = 0; a < 3; ++a) {
      if (g.counts[a] > WindGrid::kMaxNodes || nodes > WindGrid::kMaxNodes / g.counts[a])
        fail("Counts x Times: more than " + std::to_string(WindGrid::kMaxNodes) +
             " nodes (the limit of a wind grid)", countsLine_);
      nodes *= g.counts[a];
    }
    g.values.reserve(static_cast<std::size_t>(nodes));
    while (lines_.next(line)) {
      if (line.empty()) continue;
      if (static_cast<std::int64_t>(g.values.size()) == nodes)
        fail("more value lines than Counts x Times give (" + std::to_string(nodes) + ")");
      g.values.push_back(triple(line));
    }
    if (static_cast<std::int64_t>(g.values.size()) != nodes)
      fail(std::to_string(g.values.size()) + " value lines, Counts x Times need " +
               std::to_string(nodes),
           lines_.number());
    g.validate();  // every check has been made above; this one cannot fail
    return g;
  }

 private:
  [[noreturn]] void fail(const std::string& text, int line = -1) const {
    throw SceneError({{source_, line < 0 ? lines_.number() : line, text}});
  }

  double number(std::string_view what, std::string_view token) const {
    double x = 0.0;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), x);
    if (ec == std::errc::result_out_of_range)
      fail(std::string(what) + ": '" + std::string(token) + "' is out of range");
    if (ec != std::errc() || end != token.data() + token.size())
      fail(std::string(what) + ": '" + std::string(token) + "' is not a number");
    if (!std::isfinite(x)) fail(std::string(what) + ": '" + std::string(token) + "' is not finite");
    return x;
  }

  // Whitespace- or comma-separated tokens.
  static std::vector<std::string_view> tokens(std::string_view s) {
    std::vector<std::string_view> out;
    std::size_t i = 0;
    while (i < s.size()) {
      while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == ',')) ++i;
      std::size_t j = i;
      while (j < s.size() && s[j] != ' ' && s[j] != '\t' && s[j] != ',') ++j;
      if (j > i) out.push_back(s.substr(i, j - i));
      i = j;
    }
    return out;
  }

  // `(x, y, z)`.
  Vec3 vector(std::string_view key, std::string_view value) const {
    if (value.size() < 2 || value.front() != '(' || value.back() != ')')
      fail(std::string(key) + ": expected (x, y, z)");
    const auto t = tokens(value.substr(1, value.size() - 2));
    if (t.size() != 3) fail(std::string(key) + ": expected 3 numbers, got " + std::to_string(t.size()));
    return Vec3(number(key, t[0]), number(key, t[1]), number(key, t[2]));
  }

  std::array<std::int64_t, 3> integers(std::string_view key, std::string_view value) {
    countsLine_ = lines_.number();
    const Vec3 v = vector(key, value);
    std::array<std::int64_t, 3> out{};
    for (int a = 0; a < 3; ++a) {
      if (!(v[a] >= 1.0) || v[a] != std::floor(v[a]))
        fail(std::string(key) + ": every count must be a whole number >= 1");
      if (v[a] > static_cast<double>(WindGrid::kMaxNodes))
        fail(std::string(key) + ": more than " + std::to_string(WindGrid::kMaxNodes) +
             " nodes (the limit of a wind grid)");
      out[static_cast<std::size_t>(a)] = static_cast<std::int64_t>(v[a]);
    }
    return out;
  }

  std::vector<double> timeList(std::string_view value) const {
    const auto t = tokens(value);
    if (t.empty()) fail("Times: expected at least one time (s)");
    if (t.size() > static_cast<std::size_t>(WindGrid::kMaxNodes))
      fail("Times: more than " + std::to_string(WindGrid::kMaxNodes) + " times");
    std::vector<double> out;
    for (std::string_view token : t) {
      out.push_back(number("Times", token));
      if (out.size() > 1 && !(out.back() > out[out.size() - 2]))
        fail("Times: must increase strictly, got " + std::string(token) + " after " +
             std::string(t[out.size() - 2]));
    }
    return out;
  }

  Vec3 triple(std::string_view line) const {
    const auto t = tokens(line);
    if (t.size() != 3)
      fail("expected 3 numbers (vx vy vz, m/s), got " + std::to_string(t.size()));
    return Vec3(number("value", t[0]), number("value", t[1]), number("value", t[2]));
  }

  Lines lines_;
  const std::string& source_;
  int countsLine_ = 0;
};

}  // namespace

WindGrid parseWindGrid(std::string_view text, const std::string& sourceName) {
  return Reader(text, sourceName).read();
}

std::shared_ptr<const WindGrid> loadWindGridFile(const std::string& path, std::size_t maxBytes) {
  maxBytes = std::min(maxBytes, kMaxWindGridBytes);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw SceneError({{path, 0, "cannot open the wind grid file"}});
  // Not a device or a pipe, which could be endless or block.
  if (!std::filesystem::is_regular_file(path, ec))
    throw SceneError({{path, 0, "the wind grid file is not a regular file"}});
  const std::string text = loaders::detail::readBoundedFile(
      path, maxBytes, "wind grid file", [maxBytes](std::optional<std::uintmax_t> size) {
        if (size)
          return "wind grid file of " + std::to_string(*size) +
                 " bytes is larger than the limit of " + std::to_string(maxBytes);
        return "wind grid file is larger than the limit of " + std::to_string(maxBytes) + " bytes";
      });
  auto grid = std::make_shared<WindGrid>(parseWindGrid(text, path));
  grid->source = path;
  return grid;
}

}  // namespace gale
