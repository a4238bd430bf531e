#pragma once
/// \file
/// Private to the scene loader: the limits of one load and the errors and warnings it collects,
/// each printed as `file:line: message`.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "gale/loaders/scene_loader.h"
#include "suggest.h"

namespace gale::loaders::detail {

/// Each limit at most its default (see SceneLimits); the error limit at least 1.
SceneLimits clamped(const SceneLimits& limits);

/// The message for a scene of `size` bytes (a number, or "over N") past `limit` bytes.
std::string sizeProblem(const std::string& size, std::size_t limit);

/// A token as quoted in a message: long ones are cut (they are up to kMaxSceneTokenLength long).
std::string shown(std::string_view s);

/// The diagnostics of one load. At most limits().errors errors (and as many warnings) are kept;
/// the rest are counted and summarised. Lives as long as the load.
class Diagnostics {
 public:
  Diagnostics(std::string source, const SceneLimits& limits);

  void error(int line, std::string text);
  void warning(int line, std::string text);

  const SceneLimits& limits() const { return limits_; }
  const std::string& source() const { return source_; }
  /// Errors were dropped: the rest of the input is not worth looking at.
  bool overflowed() const { return droppedErrors_ > 0; }
  /// Errors are still being listed (so a costly hint for one is still worth making).
  bool listing() const { return errors_.size() < limits_.errors; }

  /// Throws SceneError with every error, sorted by line, if there is any; else returns the
  /// warnings.
  std::vector<SceneDiagnostic> finish();

  /// What is left of the load's budget for suggestions (see suggestion()).
  std::size_t suggestionBudget = kSuggestionBudget;

 private:
  std::string source_;
  SceneLimits limits_;
  std::vector<SceneDiagnostic> errors_;
  std::vector<SceneDiagnostic> warnings_;
  std::size_t droppedErrors_ = 0;    // errors past limits_.errors
  std::size_t droppedWarnings_ = 0;  // warnings past limits_.errors
};

}  // namespace gale::loaders::detail
