#pragma once
/// \file
/// The one table of compiled backends. Nothing else in gale knows which engines were built.

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gale/core/backend.h"

namespace gale {

/// One row of the backend table. `create` is null when the engine was not compiled in.
struct BackendEntry {
  std::string_view name;
  std::string_view description;
  std::unique_ptr<Backend> (*create)();
};

/// Every backend gale knows of, compiled or not, in a fixed order.
std::span<const BackendEntry> backendTable();

/// Names of the compiled backends, in table order.
std::vector<std::string> availableBackends();

/// Creates the named backend. Throws std::invalid_argument naming the compiled backends when the
/// name is unknown or that engine was not compiled.
std::unique_ptr<Backend> createBackend(std::string_view name);

}  // namespace gale
