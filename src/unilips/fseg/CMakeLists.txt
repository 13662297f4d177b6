# fseg: the f_seg ensemble of §3.2 on LibTorch. The only library that links LibTorch; its public
# headers never include LibTorch's (ScriptModule is an opaque handle), so dependants build fast.
unilips_module(fseg
  SOURCES captioner.cpp closed_set_segmenter.cpp ensemble.cpp image_text_scorer.cpp loader.cpp
          mask_generator.cpp masks.cpp pixel_scorer.cpp proposals.cpp rerank.cpp
          script_module.cpp vocabulary.cpp vote.cpp
  DEPS unilips::core unilips::io opencv::core opencv::imgproc
  PRIVATE_DEPS torch yaml-cpp)
# torch is an IMPORTED target: its headers come in as system headers (no -Wall noise).
