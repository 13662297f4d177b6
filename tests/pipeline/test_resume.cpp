// Resumable runs (run.hpp "Resuming"): a run that stops in the middle of a stage keeps the
// stages it finished in OUT.partial, and the next run continues from there and writes the same
// files as an uninterrupted run; a changed setting reruns its stage and the later ones only.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "../support/same_outputs.hpp"
#include "unilips/pipeline/run.hpp"
#include "unilips/sim/simulator.hpp"

using namespace unilips;
namespace fs = std::filesystem;

namespace {

fs::path tempPath(const std::string& name) {
  return fs::temp_directory_path() / ("unilips_resume_" + name + "_" + std::to_string(::getpid()));
}

class Resume : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sim::SimConfig c;
    c.frames = 12;
    c.world.seed = 5;
    sim::simulate(c, tempPath("drive"));
    pipeline::RunConfig run;
    run.densify.write_scans = false;
    pipeline::runPipeline(tempPath("drive"), tempPath("whole"), run);
  }
  static void TearDownTestSuite() {
    for (const char* n : {"drive", "whole"}) fs::remove_all(tempPath(n));
  }
};

// Files a finished run must not leave behind: the temporary per-scan files of its stages.
std::vector<std::string> temporaryFiles(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().extension() == ".tmp") out.push_back(e.path().string());
  return out;
}

struct Interrupted : std::runtime_error {
  Interrupted() : std::runtime_error("interrupted") {}
};

}  // namespace

TEST_F(Resume, StoppedInTheMiddleOfAStageResumesToTheSameFiles) {
  const fs::path out = tempPath("stopped");
  pipeline::RunConfig run;
  run.densify.write_scans = false;
  // Stop half way through the fusion stage's IWU.
  const auto stop = [](const std::string& stage, int done, int total) {
    if (stage == "iwu" && done >= total / 2) throw Interrupted();
  };
  EXPECT_THROW(pipeline::runPipeline(tempPath("drive"), out, run, stop), Interrupted);
  EXPECT_FALSE(fs::exists(out));
  const fs::path partial = out.string() + ".partial";
  ASSERT_TRUE(fs::exists(partial / "state" / "image.bin"));
  EXPECT_FALSE(fs::exists(partial / "state" / "fusion.bin"));
  EXPECT_FALSE(fs::exists(partial / "metrics.json"));

  const auto resumed = pipeline::runPipeline(tempPath("drive"), out, run);
  EXPECT_EQ(resumed.stages_skipped, (std::vector<std::string>{"lidar", "mapping", "image"}));
  EXPECT_EQ(resumed.stages_run, (std::vector<std::string>{"fusion", "boxes", "densify"}));
  EXPECT_FALSE(fs::exists(partial));
  EXPECT_EQ(temporaryFiles(out), std::vector<std::string>{});
  EXPECT_EQ(temporaryFiles(tempPath("whole")), std::vector<std::string>{});
  unilips::test::expectSameOutputs(tempPath("whole"), out);
  unilips::test::expectSameOutputs(out, tempPath("whole"));
  fs::remove_all(out);
}

TEST_F(Resume, AChangedSettingRerunsItsStageAndTheLaterOnes) {
  const fs::path out = tempPath("changed");
  fs::copy(tempPath("whole"), out, fs::copy_options::recursive);
  pipeline::RunConfig run;
  run.densify.write_scans = false;
  run.boxes.smooth = false;
  const auto s = pipeline::runPipeline(tempPath("drive"), out, run);
  EXPECT_EQ(s.stages_run, (std::vector<std::string>{"boxes", "densify"}));
  // Back to the first settings: the boxes stage runs again and gives the first files.
  run.boxes.smooth = true;
  const auto back = pipeline::runPipeline(tempPath("drive"), out, run);
  EXPECT_EQ(back.stages_run, (std::vector<std::string>{"boxes", "densify"}));
  unilips::test::expectSameOutputs(tempPath("whole"), out);
  // --overwrite recomputes everything.
  run.overwrite = true;
  EXPECT_EQ(pipeline::runPipeline(tempPath("drive"), out, run).stages_run.size(), 6u);
  // A damaged checkpoint counts as absent: its stage and the later ones run again.
  const fs::path state = out / "state" / "mapping.bin";
  fs::resize_file(state, fs::file_size(state) / 2);
  run.overwrite = false;
  const auto repaired = pipeline::runPipeline(tempPath("drive"), out, run);
  EXPECT_EQ(repaired.stages_skipped, (std::vector<std::string>{"lidar"}));
  unilips::test::expectSameOutputs(tempPath("whole"), out);
  fs::remove_all(out);
}

TEST(ResumeFolder, AFolderThatIsNotARunIsRefused) {
  sim::SimConfig c;
  c.frames = 2;
  c.camera = false;
  sim::simulate(c, tempPath("tiny"));
  const fs::path out = tempPath("foreign");
  fs::create_directories(out.string() + ".partial");
  std::ofstream(out.string() + ".partial/notes.txt") << "user data";
  EXPECT_THROW(pipeline::runPipeline(tempPath("tiny"), out, {}), std::runtime_error);
  EXPECT_TRUE(fs::exists(out.string() + ".partial/notes.txt"));
  fs::remove_all(out.string() + ".partial");
  fs::remove_all(tempPath("tiny"));
}

// A stage's files are written while the next stage computes: when they cannot be written, the
// run fails with the file named, keeps no checkpoint of that stage or a later one, and leaves
// no finished-looking OUT; the next run then does that stage again.
TEST_F(Resume, AStageWhoseFilesCannotBeWrittenFailsTheRunAndRunsAgain) {
  const fs::path out = tempPath("unwritable");
  const fs::path partial = out.string() + ".partial";
  pipeline::RunConfig run;
  run.densify.write_scans = false;
  // As the LiDAR branch ends, a plain file takes the place of the mos_init folder.
  const auto block = [&](const std::string& stage, int done, int total) {
    if (stage == "mos" && done == total) std::ofstream(partial / "mos_init") << "in the way";
  };
  try {
    pipeline::runPipeline(tempPath("drive"), out, run, block);
    FAIL() << "the run went on without its mos_init files";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("mos_init"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out));
  for (const char* stage : {"lidar", "mapping", "image", "fusion"})
    EXPECT_FALSE(fs::exists(partial / "state" / (std::string(stage) + ".bin"))) << stage;
  fs::remove(partial / "mos_init");
  const auto again = pipeline::runPipeline(tempPath("drive"), out, run);
  EXPECT_EQ(again.stages_run.size(), 6u);
  unilips::test::expectSameOutputs(tempPath("whole"), out);
  fs::remove_all(out);
}

// The dense scans are written on a thread of their own while later frames compute: one that
// cannot be written fails the run with its file named, and the next run does the densify stage
// again, to the same dense scans as a run that never failed.
TEST_F(Resume, ADenseScanThatCannotBeWrittenFailsTheRunAndRunsAgain) {
  const fs::path out = tempPath("dense_unwritable");
  const fs::path partial = out.string() + ".partial";
  const fs::path blocked = partial / "dense" / "velodyne" / "0000000008.bin";
  pipeline::RunConfig run;  // dense scans written (the default)
  // Once the densify stage has finished two frames, a folder takes the place of frame 8's scan.
  const auto block = [&](const std::string& stage, int done, int) {
    if (stage == "densify" && done == 2) fs::create_directories(blocked / "in_the_way");
  };
  try {
    pipeline::runPipeline(tempPath("drive"), out, run, block);
    FAIL() << "the run went on without frame 8's dense scan";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(blocked.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(partial / "state" / "densify.bin"));
  EXPECT_TRUE(fs::exists(partial / "state" / "boxes.bin"));  // the stages before are kept
  fs::remove_all(blocked);
  const auto again = pipeline::runPipeline(tempPath("drive"), out, run);
  EXPECT_EQ(again.stages_run, std::vector<std::string>{"densify"});
  const fs::path clean = tempPath("dense_clean");
  pipeline::runPipeline(tempPath("drive"), clean, run);
  unilips::test::expectSameOutputs(clean, out);  // the dense scans included
  std::size_t scans = 0;
  for (const auto& e : fs::directory_iterator(out / "dense" / "velodyne"))
    scans += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(scans, 12u);
  fs::remove_all(out);
  fs::remove_all(clean);
}
