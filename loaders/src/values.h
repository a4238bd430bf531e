#pragma once
/// \file
/// Private to the scene loader: the readers of one key's value (numbers, vectors `(x, y, z)`,
/// quaternions `(w, x, y, z)`, flags, choices among names), each reporting its own
/// `file:line: message` and returning empty on failure.

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "diagnostics.h"
#include "gale/core/scene.h"
#include "lexer.h"

namespace gale::loaders::detail {

/// `v` scaled to unit length, or `v` itself when its length is 1 to rounding: normalising again
/// would move it by an ulp, and a scene written out and read back would not be the same.
template <typename T>
T unitLength(const T& v) {
  const double n = v.norm();
  return std::abs(n - 1.0) <= 4.0 * std::numeric_limits<double>::epsilon() ? v : v.normalized();
}

/// Reads the values of blocks, reporting to the diagnostics of one load (which it must not
/// outlive). The `get`-less readers take an entry; the others look the key up, and are empty
/// without an error when it is absent (unless said otherwise).
class Values {
 public:
  explicit Values(Diagnostics& d) : d_(d) {}

  Diagnostics& diagnostics() { return d_; }
  void error(int line, std::string text) { d_.error(line, std::move(text)); }

  /// "Block Key", the prefix of a message about a key.
  static std::string where(const Block& b, std::string_view key);
  /// The entry of `key`, or null.
  static const Entry* entry(const Block& b, std::string_view key);
  /// Reports "Block: missing required key 'Key'" at the block's line.
  void missing(const Block& b, std::string_view key);
  /// The entry of a key that must be given, or null after reporting it missing.
  const Entry* required(const Block& b, std::string_view key);

  std::optional<double> number(const Block& b, std::string_view key, const Entry& e);
  /// `N` = 3: `(x, y, z)`; `N` = 4: `(w, x, y, z)`.
  template <std::size_t N>
  std::optional<std::array<double, N>> tuple(const Block& b, std::string_view key, const Entry& e);
  std::optional<Vec3> vec3(const Block& b, std::string_view key, const Entry& e);
  std::optional<bool> flag(const Block& b, std::string_view key, const Entry& e);

  std::optional<double> getNumber(const Block& b, std::string_view key);
  std::optional<Vec3> getVec3(const Block& b, std::string_view key);
  std::optional<bool> getFlag(const Block& b, std::string_view key);
  /// A vector that must be given: reports it missing otherwise.
  std::optional<Vec3> requiredVec3(const Block& b, std::string_view key);

  /// A number > 0 (sizes, densities, masses); reported missing if `isRequired`.
  std::optional<double> positive(const Block& b, std::string_view key, bool isRequired = true);
  /// A number >= 0.
  std::optional<double> nonNegative(const Block& b, std::string_view key);
  /// A random seed: a whole number in [0, 2^53].
  std::optional<std::uint64_t> seed(const Block& b, std::string_view key);
  /// The index of one of `options` (exact spelling); reports an error with a suggestion otherwise.
  std::optional<std::size_t> choice(const Block& b, std::string_view key,
                                    const std::vector<std::string_view>& options);
  /// The block's `DragLaw`: `Rhodes` or `Standard`; the old name `Seed` of `Rhodes` is still
  /// read, with a warning.
  std::optional<DragLaw> dragLaw(const Block& b);

  /// Keys that only make sense together with another key's value: reports each of `keys` given
  /// when not `ok`; `needs` names what they need.
  void requireContext(const Block& b, std::initializer_list<std::string_view> keys, bool ok,
                      const std::string& needs);

  /// Whether the Name `e` of a body or joint fits the name length limit less `reserved`
  /// characters that will be appended to it; reports it otherwise.
  bool nameFits(const Block& b, const Entry& e, std::size_t reserved = 0);

 private:
  template <typename T>
  using Reader = std::optional<T> (Values::*)(const Block&, std::string_view, const Entry&);
  /// `read` of `e`, or empty without `e`.
  template <typename T>
  std::optional<T> readIf(const Entry* e, const Block& b, std::string_view key, Reader<T> read);

  Diagnostics& d_;
};

}  // namespace gale::loaders::detail
