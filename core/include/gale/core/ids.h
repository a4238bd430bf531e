#pragma once
/// \file
/// Small value handles for bodies and joints. A default-constructed id is null.
///
/// An id is a slot and a generation. A Backend reuses the slot of a removed body (or joint) for a
/// later one and bumps the slot's generation when it frees it, so the old id is *stale*: every
/// Backend method rejects it instead of silently reaching the new occupant. `BodyId{i}` (the
/// generation left at 0) is the first body ever put in slot i, which is every body of a backend
/// that never removes one: a scene's body i is `BodyId{i}`.

#include <cstdint>
#include <limits>

namespace gale {

/// Refers to a body of one Backend (or one Scene): its slot and the slot's generation.
struct BodyId {
  static constexpr std::uint32_t kNull = std::numeric_limits<std::uint32_t>::max();
  /// Slot: the index into Backend::readStates' array. kNull: no body.
  std::uint32_t index = kNull;
  /// Removals of this slot before the body was created (0 for the slot's first body).
  std::uint32_t generation = 0;

  /// Not null. Says nothing about whether the body still exists (Backend::isLive does).
  constexpr bool valid() const { return index != kNull; }
  /// Same slot and same generation.
  friend constexpr bool operator==(BodyId, BodyId) = default;
};

/// Refers to a joint of one Backend: its slot and the slot's generation (as for BodyId; joints
/// of all kinds share one set of slots).
struct JointId {
  static constexpr std::uint32_t kNull = std::numeric_limits<std::uint32_t>::max();
  /// Slot. kNull: no joint.
  std::uint32_t index = kNull;
  /// Removals of this slot before the joint was created (0 for the slot's first joint).
  std::uint32_t generation = 0;

  /// Not null. Says nothing about whether the joint still exists (Backend::isLive does).
  constexpr bool valid() const { return index != kNull; }
  /// Same slot and same generation.
  friend constexpr bool operator==(JointId, JointId) = default;
};

}  // namespace gale
