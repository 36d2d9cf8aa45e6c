// The scene run loop's reliability: a run stopped (at its end, by a periodic checkpoint or by
// SIGTERM) and restarted from its checkpoint writes the same load.csv and reaches the same
// state, bit for bit, as one that ran straight through; a checkpoint of another run or a
// damaged one is refused with exit code 2.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "panel.h"
#include "scene_run.h"
#include "state_digest.h"
#include "test_files.h"

using namespace rolldem;
using namespace rolldem::testing_support;
namespace fs = std::filesystem;

namespace {

struct Outcome {
  SceneRunResult result;
  Digests state;
  std::string load_csv;
};

struct RunSpec {
  long long steps = 301;
  fs::path restart = {};
  double checkpoint_every = 0.0;  // m
  std::string rate = "1";         // the parameter a restart checks (the scene keeps 1 m/s)
  std::function<void(const Simulation&)> each_step = {};  // called once a step, after it
};

// The L.G. panel loaded at 1 m/s with dt 2e-6 s: a load row every 5 steps, a snapshot at
// step 50; its pair list is rebuilt along the run.
Outcome run_panel(const fs::path& out, const RunSpec& spec) {
  PanelDef def;
  def.grains = PanelGrains::large;
  def.rate = 1.0;
  Simulation sim(1e-3);
  const Panel panel = build_panel(sim, def);
  SceneRunOptions o;
  o.dt = 2e-6;
  o.steps = spec.steps;
  o.load_interval = 1e-5;
  o.snapshots = {1e-4};
  o.until = 1e-3;
  o.out = out;
  o.pictures = false;
  o.progress = false;
  o.parameters = {{"rate", spec.rate}};
  o.restart = spec.restart;
  o.checkpoint_every = spec.checkpoint_every;
  const SceneProbe probe{[&] { return def.rate * sim.time(); },
                         [&] {
                           if (spec.each_step) spec.each_step(sim);
                           return panel_load(sim, panel);
                         }};
  Outcome r;
  r.result = run_scene(sim, probe, o, "test");
  r.state = digests(sim);
  r.load_csv = file_contents(out / "load.csv");
  return r;
}

class SceneRun : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fresh_test_folder("rolldem_scene_run");
    straight_ = run_panel(dir_ / "straight", {});
    ASSERT_EQ(straight_.result.exit_code, 0) << straight_.result.message;
  }
  void TearDown() override { fs::remove_all(dir_); }

  void expect_same_as_straight(const Outcome& got) const {
    EXPECT_EQ(got.result.exit_code, 0) << got.result.message;
    EXPECT_EQ(got.load_csv, straight_.load_csv);
    ASSERT_EQ(got.state.size(), straight_.state.size());
    for (std::size_t k = 0; k < got.state.size(); ++k)
      EXPECT_EQ(got.state[k].second, straight_.state[k].second) << got.state[k].first << " differs";
  }

  fs::path dir_;
  Outcome straight_;
};

}  // namespace

TEST_F(SceneRun, RestartAfterTheEndOfAShorterRunIsBitForBit) {
  // 151 steps: the shorter run closes load.csv with a partial row that the restart must not
  // inherit.
  const Outcome half = run_panel(dir_ / "half", {.steps = 151});
  ASSERT_EQ(half.result.exit_code, 0) << half.result.message;
  EXPECT_NE(half.load_csv, straight_.load_csv.substr(0, half.load_csv.size()))
      << "the partial last row";
  EXPECT_TRUE(fs::exists(dir_ / "half" / "snapshot-0.1mm.csv"));
  expect_same_as_straight(run_panel(dir_ / "continued", {.restart = dir_ / "half" / "checkpoint.bin"}));
}

TEST_F(SceneRun, SigtermStopsAtTheEndOfTheStepAndTheRestartIsBitForBit) {
  const Outcome stopped = run_panel(dir_ / "stopped", {.each_step = [](const Simulation& sim) {
                                                         if (sim.step_count() == 97) std::raise(SIGTERM);
                                                       }});
  EXPECT_EQ(stopped.result.exit_code, 128 + SIGTERM);
  EXPECT_EQ(stopped.result.steps, 97);
  EXPECT_NE(stopped.result.message.find("interrupted by SIGTERM at step 97"), std::string::npos)
      << stopped.result.message;
  EXPECT_NE(file_contents(dir_ / "stopped" / "run.json").find("interrupted by SIGTERM"), std::string::npos);
  EXPECT_EQ(stopped.load_csv.substr(0, 200), straight_.load_csv.substr(0, 200));
  expect_same_as_straight(
      run_panel(dir_ / "continued", {.restart = dir_ / "stopped" / "checkpoint.bin"}));
}

TEST_F(SceneRun, PeriodicCheckpointByDisplacementRestartsBitForBit) {
  // Every 0.1 mm (50 steps): the first one is copied away when it appears.
  const fs::path first = dir_ / "first.bin";
  long long copied_at = 0;
  const Outcome periodic = run_panel(
      dir_ / "periodic", {.checkpoint_every = 1e-4, .each_step = [&](const Simulation& sim) {
                            const fs::path written = dir_ / "periodic" / "checkpoint.bin";
                            if (copied_at == 0 && fs::exists(written)) {
                              fs::copy_file(written, first);
                              copied_at = sim.step_count() - 1;
                            }
                          }});
  EXPECT_EQ(copied_at, 50);
  EXPECT_EQ(periodic.load_csv, straight_.load_csv) << "checkpoints do not change the run";
  expect_same_as_straight(run_panel(dir_ / "continued", {.restart = first}));
}

TEST_F(SceneRun, RestartRefusesAnotherRunsOrADamagedCheckpoint) {
  const fs::path checkpoint = dir_ / "straight" / "checkpoint.bin";
  const Outcome other = run_panel(dir_ / "other", {.restart = checkpoint, .rate = "2"});
  EXPECT_EQ(other.result.exit_code, 2);
  EXPECT_NE(other.result.message.find("written by a run with rate=1, this one has rate=2"),
            std::string::npos)
      << other.result.message;
  std::string bytes = file_contents(checkpoint);
  bytes[bytes.size() / 2] ^= 1;
  const fs::path damaged = dir_ / "damaged.bin";
  std::ofstream(damaged, std::ios::binary) << bytes;
  const Outcome refused = run_panel(dir_ / "refused", {.restart = damaged});
  EXPECT_EQ(refused.result.exit_code, 2);
  EXPECT_EQ(refused.result.message, "--restart: " + damaged.string() + ": corrupted: checksum mismatch");
}
