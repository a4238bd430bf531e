#pragma once
/// \file
/// Counts the calls of the global operator new (single and array forms) between a start and a
/// stop. Linking allocation_counter.cpp into a test program replaces the global operator new and
/// delete of that whole program, so it goes only into programs of their own (see
/// tests/support/CMakeLists.txt).

namespace gale::testing {

/// Sets the count to zero and starts counting.
void startCountingAllocations();

/// Stops counting and returns the number of allocations since startCountingAllocations().
long stopCountingAllocations();

}  // namespace gale::testing
