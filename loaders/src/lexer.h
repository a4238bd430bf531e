#pragma once
/// \file
/// Private to the scene loader: pass 1, the text cut into blocks of `Key: value` entries, each
/// with its line number. Comments (`#` to the end of the line) and blank lines are dropped; the
/// block types and their keys are checked against schemas(), and the limits on sizes and counts
/// are applied.

#include <cstddef>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "diagnostics.h"
#include "schema.h"

namespace gale::loaders::detail {

/// `s` without leading and trailing spaces, tabs and line ends.
std::string_view trim(std::string_view s);

/// The value of one key, and its 1-based line.
struct Entry {
  std::string value;
  int line = 0;
};

/// One block: its type (static storage, see schemas()), the line of its type line and its keys.
struct Block {
  const BlockSchema* schema = nullptr;
  int line = 0;
  std::map<std::string, Entry, std::less<>> entries;
};

/// The blocks of one scene text.
struct LexedScene {
  std::vector<Block> blocks;
  std::size_t explicitBodies = 0;  ///< Box, Sphere and Cylinder blocks.
  bool stopped = false;            ///< A limit was passed: the scene is not to be built.
};

/// Cuts `text` into blocks, reporting every problem to `diagnostics`.
LexedScene splitBlocks(std::string_view text, Diagnostics& diagnostics);

}  // namespace gale::loaders::detail
