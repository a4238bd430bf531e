#include "values.h"

#include <algorithm>
#include <cctype>
#include <charconv>

namespace gale::loaders::detail {

namespace {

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

}  // namespace

std::string Values::where(const Block& b, std::string_view key) {
  return std::string(b.schema->name) + " " + std::string(key);
}

const Entry* Values::entry(const Block& b, std::string_view key) {
  const auto it = b.entries.find(key);
  return it == b.entries.end() ? nullptr : &it->second;
}

void Values::missing(const Block& b, std::string_view key) {
  d_.error(b.line, std::string(b.schema->name) + ": missing required key '" + std::string(key) + "'");
}

const Entry* Values::required(const Block& b, std::string_view key) {
  const Entry* e = entry(b, key);
  if (!e) missing(b, key);
  return e;
}

std::optional<double> Values::number(const Block& b, std::string_view key, const Entry& e) {
  double x = 0.0;
  const NumberStatus status = readNumber(e.value, x);
  if (status == NumberStatus::NotFinite) {
    d_.error(e.line, where(b, key) + ": value must be finite, got '" + shown(e.value) + "'");
    return std::nullopt;
  }
  if (status != NumberStatus::Ok) {
    d_.error(e.line, where(b, key) + ": " + numberProblem(status, shown(e.value)));
    return std::nullopt;
  }
  return x;
}

template <std::size_t N>
std::optional<std::array<double, N>> Values::tuple(const Block& b, std::string_view key,
                                                   const Entry& e) {
  std::string_view s = trim(e.value);
  const char* shape = N == 3 ? "(x, y, z)" : "(w, x, y, z)";
  if (s.size() < 2 || s.front() != '(' || s.back() != ')') {
    d_.error(e.line, where(b, key) + ": expected " + shape + ", got '" + shown(e.value) + "'");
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
      d_.error(e.line, where(b, key) + ": components must be finite, got '" + shown(e.value) + "'");
      return std::nullopt;
    }
    if (status != NumberStatus::Ok) {
      d_.error(e.line, where(b, key) + ": " + numberProblem(status, shown(item)) + " in " +
                           shown(e.value));
      return std::nullopt;
    }
    ++count;
    if (comma == std::string_view::npos) break;
    s = s.substr(comma + 1);
  }
  if (count != N) {
    d_.error(e.line, where(b, key) + ": expected " + std::to_string(N) + " components " + shape +
                         ", got '" + shown(e.value) + "'");
    return std::nullopt;
  }
  return out;
}

template std::optional<std::array<double, 3>> Values::tuple<3>(const Block&, std::string_view,
                                                               const Entry&);
template std::optional<std::array<double, 4>> Values::tuple<4>(const Block&, std::string_view,
                                                               const Entry&);

std::optional<Vec3> Values::vec3(const Block& b, std::string_view key, const Entry& e) {
  const auto t = tuple<3>(b, key, e);
  if (!t) return std::nullopt;
  return Vec3((*t)[0], (*t)[1], (*t)[2]);
}

std::optional<bool> Values::flag(const Block& b, std::string_view key, const Entry& e) {
  std::string v = e.value;
  std::transform(v.begin(), v.end(), v.begin(), [](unsigned char c) { return std::tolower(c); });
  if (v == "true" || v == "yes" || v == "on" || v == "1") return true;
  if (v == "false" || v == "no" || v == "off" || v == "0") return false;
  d_.error(e.line, where(b, key) + ": expected true or false, got '" + shown(e.value) + "'");
  return std::nullopt;
}

template <typename T>
std::optional<T> Values::readIf(const Entry* e, const Block& b, std::string_view key, Reader<T> read) {
  return e ? (this->*read)(b, key, *e) : std::nullopt;
}

std::optional<double> Values::getNumber(const Block& b, std::string_view key) {
  return readIf(entry(b, key), b, key, &Values::number);
}

std::optional<Vec3> Values::getVec3(const Block& b, std::string_view key) {
  return readIf(entry(b, key), b, key, &Values::vec3);
}

std::optional<bool> Values::getFlag(const Block& b, std::string_view key) {
  return readIf(entry(b, key), b, key, &Values::flag);
}

std::optional<Vec3> Values::requiredVec3(const Block& b, std::string_view key) {
  return readIf(required(b, key), b, key, &Values::vec3);
}

std::optional<double> Values::positive(const Block& b, std::string_view key, bool isRequired) {
  const Entry* e = entry(b, key);
  if (!e) {
    if (isRequired) missing(b, key);
    return std::nullopt;
  }
  const auto x = number(b, key, *e);
  if (x && !(*x > 0.0)) {
    d_.error(e->line, where(b, key) + ": must be > 0, got " + shown(e->value));
    return std::nullopt;
  }
  return x;
}

std::optional<double> Values::nonNegative(const Block& b, std::string_view key) {
  const Entry* e = entry(b, key);
  if (!e) return std::nullopt;
  const auto x = number(b, key, *e);
  if (x && *x < 0.0) {
    d_.error(e->line, where(b, key) + ": must be >= 0, got " + shown(e->value));
    return std::nullopt;
  }
  return x;
}

std::optional<std::uint64_t> Values::seed(const Block& b, std::string_view key) {
  const Entry* e = entry(b, key);
  if (!e) return std::nullopt;
  const auto x = number(b, key, *e);
  if (!x) return std::nullopt;
  if (*x < 0.0 || *x != std::floor(*x) || *x > 9007199254740992.0) {
    d_.error(e->line, where(b, key) + ": must be a whole number >= 0");
    return std::nullopt;
  }
  return static_cast<std::uint64_t>(*x);
}

std::optional<std::size_t> Values::choice(const Block& b, std::string_view key,
                                          const std::vector<std::string_view>& options) {
  const Entry* e = entry(b, key);
  if (!e) return std::nullopt;
  for (std::size_t i = 0; i < options.size(); ++i)
    if (e->value == options[i]) return i;
  std::string list;
  for (std::size_t i = 0; i < options.size(); ++i)
    list += (i == 0 ? "" : i + 1 == options.size() ? " or " : ", ") + std::string(options[i]);
  d_.error(e->line, where(b, key) + ": expected " + list + ", got '" + shown(e->value) + "'" +
                        suggestion(e->value, options, d_.suggestionBudget));
  return std::nullopt;
}

std::optional<DragLaw> Values::dragLaw(const Block& b) {
  const Entry* e = entry(b, "DragLaw");
  if (e && e->value == "Seed") {
    d_.warning(e->line,
               where(b, "DragLaw") + ": 'Seed' is the old name of 'Rhodes'; read as Rhodes");
    return DragLaw::Rhodes;
  }
  const auto law = choice(b, "DragLaw", {"Rhodes", "Standard"});
  if (!law) return std::nullopt;
  return *law == 0 ? DragLaw::Rhodes : DragLaw::Standard;
}

void Values::requireContext(const Block& b, std::initializer_list<std::string_view> keys, bool ok,
                            const std::string& needs) {
  for (std::string_view k : keys)
    if (const Entry* e = entry(b, k); e && !ok) d_.error(e->line, where(b, k) + ": needs " + needs);
}

bool Values::nameFits(const Block& b, const Entry& e, std::size_t reserved) {
  const std::size_t limit = d_.limits().nameLength;
  if (e.value.size() + reserved <= limit) return true;
  d_.error(e.line, where(b, "Name") + ": '" + shown(e.value) + "' is longer than the limit of " +
                       std::to_string(limit > reserved ? limit - reserved : 0) + " characters" +
                       (reserved ? " (the copies' names add '_' and up to 6 digits to it)" : ""));
  return false;
}

}  // namespace gale::loaders::detail
