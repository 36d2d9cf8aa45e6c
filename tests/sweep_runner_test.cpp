#include "sweep_runner.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

#include "run_status.h"
#include "sweep_test_folder.h"

namespace rolldem {
namespace {

// tests/data/fake_scene.sh stands in for a scene: it writes what a scene writes, exits with
// --fail N, and lists every run it makes in $FAKE_SCENE_LOG.
const std::filesystem::path kFakeScene = std::filesystem::path(ROLLDEM_TEST_DATA) / "fake_scene.sh";

class SweepRunner : public ::testing::Test {
 protected:
  SweepRunner() { ::setenv("FAKE_SCENE_LOG", (dir.path() / "runs.log").c_str(), 1); }
  ~SweepRunner() override {
    ::unsetenv("FAKE_SCENE_LOG");
    std::fclose(quiet_);
  }

  std::vector<SweepRun> plan(const std::vector<std::string>& extra = {}) {
    return plan_runs(kFakeScene, {parse_axis("fail=0,1"), parse_axis("k_s=1e6,1e8")}, extra, dir.path() / "sweep");
  }
  SweepOutcome run(const std::vector<SweepRun>& runs) {
    std::vector<std::string> configs;
    for (const SweepRun& r : runs) configs.push_back(planned_config(r));
    return run_sweep(runs, configs, 2, quiet_);
  }
  // The folders the fake scene ran since the last call.
  std::vector<std::string> ran() {
    std::vector<std::string> names;
    std::ifstream in(dir.path() / "runs.log");
    for (std::string line; std::getline(in, line);)
      names.push_back(std::filesystem::path(line).filename().string());
    std::filesystem::remove(dir.path() / "runs.log");
    std::sort(names.begin(), names.end());
    return names;
  }

  TestFolder dir;
  std::FILE* quiet_ = std::fopen("/dev/null", "w");
};

TEST_F(SweepRunner, CommandsPassEverySweptKeyAsItsFlagThenTheExtraArguments) {
  const std::vector<SweepRun> runs = plan({"--rate", "1.0"});
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_EQ(runs[1].folder, dir.path() / "sweep" / "fail=0,k_s=1e8");
  EXPECT_EQ(runs[1].command, (std::vector<std::string>{kFakeScene.string(), "--out", runs[1].folder.string(), "--fail",
                                                       "0", "--k-s", "1e8", "--rate", "1.0"}));
  EXPECT_EQ(planned_config(runs[1]), "fail = 0\nk_s = \"1e8\"\nrate = \"1.0\"\n");
}

TEST_F(SweepRunner, RefusedCommandIsReportedWithTheScenesError) {
  try {
    planned_config(plan({"--bad"})[0]);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "run fail=0,k_s=1e6: fake-scene: error: --bad: refused (allowed: nothing)");
  }
}

TEST_F(SweepRunner, ResumeSkipsFinishedRunsAndRerunsFailedAndInterruptedOnes) {
  const std::vector<SweepRun> runs = plan();
  SweepOutcome first = run(runs);
  EXPECT_EQ(first.succeeded, 2u);
  EXPECT_EQ(first.failed, 2u);
  EXPECT_EQ(ran().size(), 4u);
  EXPECT_EQ(read_run_status(runs[3].folder)->exit_code, 1);
  EXPECT_TRUE(std::filesystem::exists(runs[0].folder / "log.txt"));

  const SweepOutcome second = run(runs);
  EXPECT_EQ(second.skipped, 2u);
  EXPECT_EQ(ran(), (std::vector<std::string>{"fail=1,k_s=1e6", "fail=1,k_s=1e8"}));

  std::filesystem::remove(runs[0].folder / "status.json");  // as if killed mid-run
  run(runs);
  EXPECT_EQ(ran(), (std::vector<std::string>{"fail=0,k_s=1e6", "fail=1,k_s=1e6", "fail=1,k_s=1e8"}));
}

TEST_F(SweepRunner, ChangedArgumentsRerunEvenFinishedRuns) {
  run(plan());
  ran();
  run(plan({"--rate", "2"}));
  EXPECT_EQ(ran().size(), 4u);
}

}  // namespace
}  // namespace rolldem
