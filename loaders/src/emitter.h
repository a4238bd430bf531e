#pragma once
/// \file
/// Private to the scene loader: the Emitter block, its keys, and its expansion into `Count`
/// copies of one body on a grid or at seeded random positions.

#include <string_view>
#include <vector>

#include "lexer.h"
#include "scene_build.h"

namespace gale::loaders::detail {

/// The Emitter's keys (static storage).
const std::vector<std::string_view>& emitterKeys();

/// Appends the copies of the Emitter block `b`, named Name_0, Name_1, ..., to build.scene;
/// Position is the grid's first point or the random box's lowest corner. No copy is made when
/// the block is invalid or the copies would pass the body limit.
void buildEmitter(SceneBuild& build, const Block& b);

}  // namespace gale::loaders::detail
