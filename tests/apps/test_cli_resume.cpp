// `unilips run` killed with SIGKILL in the middle of a stage, then run again: the folder it
// finishes holds the same files as an uninterrupted run's (issue "End to end": resume).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "../support/same_outputs.hpp"

namespace fs = std::filesystem;

namespace {

fs::path tempPath(const std::string& name) {
  return fs::temp_directory_path() / ("unilips_cli_" + name + "_" + std::to_string(::getpid()));
}

// Starts the CLI with stdout and stderr into `log`; returns its pid.
pid_t spawn(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    std::vector<char*> argv{const_cast<char*>(UNILIPS_CLI)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(UNILIPS_CLI, argv.data());
    _exit(127);
  }
  return pid;
}

int wait(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

int run(const std::vector<std::string>& args) {
  return wait(spawn(args, tempPath("log.txt")));
}

}  // namespace

TEST(CliResume, KilledInTheMiddleOfAStageAndRunAgainGivesTheSameFiles) {
  const std::string drive = tempPath("drive"), whole = tempPath("whole"), out = tempPath("out");
  ASSERT_EQ(run({"simulate", "--frames", "12", "--seed", "4", "--out", drive}), 0);
  ASSERT_EQ(run({"run", "--input", drive, "--out", whole}), 0);

  // Kill as soon as the fusion stage's IWU reports progress (SIGKILL: no clean-up at all).
  const fs::path log = tempPath("killed.txt");
  const pid_t pid = spawn({"run", "--input", drive, "--out", out}, log);
  bool reached = false;
  for (int i = 0; i < 12000 && !reached; ++i) {  // up to 120 s
    reached = unilips::test::fileBytes(log).find("\niwu ") != std::string::npos;
    if (!reached) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(pid, SIGKILL);
  EXPECT_EQ(wait(pid), -SIGKILL);
  ASSERT_TRUE(reached) << unilips::test::fileBytes(log);
  const fs::path partial = out + ".partial";
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(fs::exists(partial / "state" / "image.bin"));
  EXPECT_FALSE(fs::exists(partial / "state" / "fusion.bin")) << "the fusion stage had finished";
  std::size_t killed_temporaries = 0;  // the killed run's per-scan files (scans, labels, matches)
  for (const auto& e : fs::directory_iterator(partial / "state"))
    killed_temporaries += e.path().extension() == ".tmp";
  EXPECT_GE(killed_temporaries, 3u);

  ASSERT_EQ(run({"run", "--input", drive, "--out", out}), 0)
      << unilips::test::fileBytes(tempPath("log.txt"));
  EXPECT_FALSE(fs::exists(partial));
  EXPECT_NE(unilips::test::fileBytes(fs::path(out) / "log.txt")
                .find("stages up to date (kept): lidar, mapping, image"),
            std::string::npos);
  unilips::test::expectSameOutputs(whole, out);
  unilips::test::expectSameOutputs(out, whole);
  for (const auto& e :
       fs::recursive_directory_iterator(out))  // none left, the killed run's neither
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  for (const auto& p : {drive, whole, out}) fs::remove_all(p);
  fs::remove(log);
  fs::remove(tempPath("log.txt"));
}
