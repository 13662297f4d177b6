#pragma once
// Frames through a TBB pipeline: work(i) for every frame i in [0, n), up to in_flight frames at
// once on TBB's threads, and then(i) after each, in frame order, one at a time. Unlike batches
// of frames separated by a barrier, no core waits for a batch's slowest frame, and the in-order
// step (scores summed in frame order, outputs stored) stays deterministic. A frame's results
// can wait for then(i) in slot i % in_flight of an array: no two frames in flight share one.
#include <tbb/parallel_pipeline.h>

#include <cstddef>

namespace unilips::pipeline {

template <class Work, class Then>
void streamFrames(std::size_t n, std::size_t in_flight, const Work& work, const Then& then) {
  std::size_t next = 0;
  using tbb::filter_mode;
  tbb::parallel_pipeline(
      in_flight, tbb::make_filter<void, std::size_t>(filter_mode::serial_in_order,
                                                     [&](tbb::flow_control& fc) -> std::size_t {
                                                       if (next == n) fc.stop();
                                                       return next < n ? next++ : 0;
                                                     }) &
                     tbb::make_filter<std::size_t, std::size_t>(filter_mode::parallel,
                                                                [&](std::size_t i) {
                                                                  work(i);
                                                                  return i;
                                                                }) &
                     tbb::make_filter<std::size_t, void>(filter_mode::serial_in_order,
                                                         [&](std::size_t i) { then(i); }));
}

}  // namespace unilips::pipeline
