#pragma once
// Internal to the pipeline (run.cpp, densify_stage.cpp).
#include <future>
#include <utility>

namespace unilips::pipeline {

// A stage's output files and checkpoint, written on a thread of their own while the next stage
// computes: the files are the slow, single-threaded end of each stage (2.6 s of a 1000-frame
// run); and the dense scans, one frame at a time. Holds one write at a time: start() and wait()
// first finish the one before, and wait() rethrows its error. The written results must not change
// until then.
class BackgroundWrite {
 public:
  template <class F>
  void start(F write) {
    wait();
    task_ = std::async(std::launch::async, std::move(write));
  }
  void wait() {
    if (task_.valid()) task_.get();
  }
  ~BackgroundWrite() {
    if (task_.valid()) task_.wait();  // a run failing elsewhere: its error is the one reported
  }

 private:
  std::future<void> task_;
};

}  // namespace unilips::pipeline
