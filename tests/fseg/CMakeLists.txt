# fseg tests: fixture TorchScript modules are compiled from source in fixtures.cpp (the only
# test file that includes LibTorch); the end-to-end test renders frames with the simulator.
unilips_test(test_fseg
  SOURCES fixtures.cpp test_ensemble.cpp test_ensemble_sim.cpp test_label_source.cpp test_label_tables.cpp test_loader.cpp test_masks.cpp
          test_proposals.cpp test_rerank.cpp test_roles.cpp test_vocabulary.cpp test_vote.cpp
  DEPS unilips::fseg unilips::pipeline unilips::io unilips::eval unilips::sim torch opencv::imgcodecs)
