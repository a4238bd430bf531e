#pragma once
/// \file
/// Private to the scene loader: what the block builders share while pass 2 builds a scene from
/// the blocks of pass 1.

#include <cstddef>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "gale/core/scene.h"
#include "values.h"

namespace gale::loaders::detail {

/// The scene being built and what is known about its bodies. Lives for one load.
struct SceneBuild {
  explicit SceneBuild(Diagnostics& diagnostics) : values(diagnostics) {}

  /// Records the name of the body about to be appended to scene.bodies, given on `line` of a
  /// `type` block; reports a duplicate.
  void registerName(std::string_view type, const std::string& name, int line) {
    if (auto it = bodyNames.find(name); it != bodyNames.end())
      values.error(line, std::string(type) + " Name: duplicate body name '" + name +
                             "' (first on line " + std::to_string(it->second.line) + ")");
    else
      bodyNames.emplace(name, NamedBody{line, scene.bodies.size()});
  }

  struct NamedBody {
    int line;           ///< Of the Name key.
    std::size_t index;  ///< Into scene.bodies.
  };

  Values values;
  Scene scene;
  /// Every body by name: joints look bodies up here (Scene::findBody is a linear search).
  std::map<std::string, NamedBody, std::less<>> bodyNames;
  std::size_t explicitBodies = 0;  ///< Box, Sphere and Cylinder blocks.
  std::size_t emittedBodies = 0;   ///< Bodies made by the Emitter blocks built so far.
};

}  // namespace gale::loaders::detail
