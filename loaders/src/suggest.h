#pragma once
/// \file
/// Private to the scene loader: the "did you mean" hints for unknown blocks, keys, choices and
/// body names.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace gale::loaders::detail {

/// Suggestions compare words of at most this many characters. Each comparison costs the product
/// of the two lengths, taken from a budget of one load: bad references among a million body names
/// must not cost a million comparisons each. Past the budget, messages come without suggestions.
inline constexpr std::size_t kMaxSuggestionLength = 64;
inline constexpr std::size_t kSuggestionBudget = 20'000'000;

/// " (did you mean 'X'?)" for the closest candidate within a small distance, else "". The first
/// of equally close candidates wins. Takes its cost from `budget`.
std::string suggestion(std::string_view word, const std::vector<std::string_view>& candidates,
                       std::size_t& budget);

}  // namespace gale::loaders::detail
