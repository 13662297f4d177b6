#pragma once
// Wall-clock timing of the pipeline's stages.
#include <chrono>

namespace unilips::pipeline {

using Clock = std::chrono::steady_clock;

// Seconds since t0.
inline double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace unilips::pipeline
