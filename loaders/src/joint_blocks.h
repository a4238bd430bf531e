#pragma once
/// \file
/// Private to the scene loader: the joint blocks (HingeJoint, FixedJoint, BallAndSocketJoint),
/// their keys and their reader.

#include <string_view>
#include <vector>

#include "lexer.h"
#include "scene_build.h"

namespace gale::loaders::detail {

/// The keys of each joint block (static storage).
const std::vector<std::string_view>& hingeJointKeys();
const std::vector<std::string_view>& fixedJointKeys();
const std::vector<std::string_view>& ballAndSocketJointKeys();

/// Builds the joints of `blocks` in order and appends the valid ones to build.scene, after
/// every body is built (so a joint may name a body defined after it).
void buildJoints(SceneBuild& build, const std::vector<Block>& blocks);

}  // namespace gale::loaders::detail
