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
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;

namespace {

fs::path tempPath(const std::string& name) {
  return fs::temp_directory_path() / ("unilips_cli_" + name + "_" + std::to_string(::getpid()));
}

std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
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

void expectSameOutputs(const fs::path& a, const fs::path& b) {
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), a);
    if (rel == "log.txt" || *rel.begin() == "state") continue;
    ASSERT_TRUE(fs::exists(b / rel)) << rel;
    ++files;
    if (rel == "metrics.json") {
      auto ma = nlohmann::json::parse(bytes(a / rel)), mb = nlohmann::json::parse(bytes(b / rel));
      for (auto* m : {&ma, &mb})
        for (auto it = m->begin(); it != m->end();)
          it = it.key().rfind("runtime.", 0) == 0 ? m->erase(it) : std::next(it);
      EXPECT_EQ(ma, mb);
    } else {
      EXPECT_TRUE(bytes(a / rel) == bytes(b / rel)) << rel << " differs";
    }
  }
  EXPECT_GT(files, 50u);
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
    reached = bytes(log).find("\niwu ") != std::string::npos;
    if (!reached) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(pid, SIGKILL);
  EXPECT_EQ(wait(pid), -SIGKILL);
  ASSERT_TRUE(reached) << bytes(log);
  const fs::path partial = out + ".partial";
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(fs::exists(partial / "state" / "image.bin"));
  EXPECT_FALSE(fs::exists(partial / "state" / "fusion.bin")) << "the fusion stage had finished";

  ASSERT_EQ(run({"run", "--input", drive, "--out", out}), 0) << bytes(tempPath("log.txt"));
  EXPECT_FALSE(fs::exists(partial));
  EXPECT_NE(
      bytes(fs::path(out) / "log.txt").find("stages up to date (kept): lidar, mapping, image"),
      std::string::npos);
  expectSameOutputs(whole, out);
  expectSameOutputs(out, whole);
  for (const auto& p : {drive, whole, out}) fs::remove_all(p);
  fs::remove(log);
  fs::remove(tempPath("log.txt"));
}
