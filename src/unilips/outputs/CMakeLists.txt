# outputs module: the pseudo labels read off the refined map (§3.4): per-scan semantics and
# moving objects (boxes and dense depth join later).
unilips_module(outputs
  SOURCES moving_objects.cpp scan_semantics.cpp
  DEPS unilips::fusion unilips::core
  PRIVATE_DEPS TBB::tbb)
