#pragma once
/// @file
/// The project's one monotonic clock: CLOCK_MONOTONIC, the clock RateLoop, the simulator's
/// real-time pacing, the launcher, the LCM relay and the conformance checker schedule against.
/// It never jumps with the wall clock; its zero is arbitrary (boot).
#include <cstdint>

namespace evoloco {

/// Nanoseconds of CLOCK_MONOTONIC.
int64_t monotonic_ns();

/// Microseconds of CLOCK_MONOTONIC (monotonic_ns() / 1000, rounded down).
inline int64_t monotonic_us() {
  return monotonic_ns() / 1000;
}

}  // namespace evoloco
