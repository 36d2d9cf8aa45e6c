// The scene run loop's reliability: a run stopped (at its end, by a periodic checkpoint or by
// SIGTERM) and restarted from its checkpoint writes the same load.csv and reaches the same
// state, bit for bit, as one that ran straight through; a checkpoint of another run or a
// damaged one is refused with exit code 2. And its health checks: a grain thrown far out by
// physics keeps the run going, a blow-up stops it with exit code 3 and keeps the rows written.
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "panel.h"
#include "scene_run.h"
#include "scene_study.h"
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
  Integrator integrator = Integrator::leapfrog;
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
  o.integrator = spec.integrator;
  const SceneProbe probe{[&] { return def.rate * sim.time(); },
                         [&] {
                           if (spec.each_step) spec.each_step(sim);
                           return panel_load(sim, panel);
                         },
                         {}};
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

TEST_F(SceneRun, RestartRefusesAnotherIntegratorAndContinuesEulerBitForBit) {
  const Outcome other = run_panel(dir_ / "verlet", {.restart = dir_ / "straight" / "checkpoint.bin",
                                                    .integrator = Integrator::velocity_verlet});
  EXPECT_EQ(other.result.exit_code, 2);
  EXPECT_NE(other.result.message.find(
                "written by a run with integrator=leapfrog, this one has integrator=velocity-verlet"),
            std::string::npos)
      << other.result.message;
  // Forward Euler kicks with the loads of the step before: the checkpoint must carry them.
  // 12 steps: Euler's kinetic energy outgrows the work put in, and the run's health check stops
  // it as unstable, at step 20 at this dt (0.6 of the estimated limit).
  const Outcome straight = run_panel(dir_ / "euler", {.steps = 12, .integrator = Integrator::euler});
  ASSERT_EQ(straight.result.exit_code, 0) << straight.result.message;
  run_panel(dir_ / "euler-half", {.steps = 7, .integrator = Integrator::euler});
  const Outcome continued = run_panel(dir_ / "euler-continued",
                                      {.steps = 12, .restart = dir_ / "euler-half" / "checkpoint.bin",
                                       .integrator = Integrator::euler});
  EXPECT_EQ(continued.result.exit_code, 0) << continued.result.message;
  EXPECT_EQ(continued.load_csv, straight.load_csv);
  ASSERT_EQ(continued.state.size(), straight.state.size());
  for (std::size_t k = 0; k < continued.state.size(); ++k)
    EXPECT_EQ(continued.state[k].second, straight.state[k].second) << continued.state[k].first;
  EXPECT_NE(straight.state, run_panel(dir_ / "leapfrog", {.steps = 12}).state)
      << "Euler must differ from the leapfrog";
  // run.json names the integrator.
  EXPECT_NE(file_contents(dir_ / "euler" / "run.json").find("\"integrator\": \"euler\""),
            std::string::npos);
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

namespace {

SceneRunOptions quiet_options(const fs::path& out, double until) {
  SceneRunOptions o;
  o.out = out;
  o.until = until;
  o.pictures = false;
  o.progress = false;
  o.load_interval = until / 20.0;
  return o;
}

int data_rows(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line;
  int rows = -1;  // the header
  while (std::getline(in, line)) ++rows;
  return rows;
}

}  // namespace

TEST(SceneRunHealth, GrainThrownFarWithItsOwnEnergyDoesNotStopTheRun) {
  // Two 5 mm grains 0.1 mm apart; one leaves at 20 m/s. By the end it is 2 m away, 100 times
  // the pair's size: far outside any fixed box around the assembly, but within what its
  // initial kinetic energy can carry it.
  Simulation sim(5e-4);
  const MassProperties mass = mass_properties(MassModel::sphere, 2000.0, 0.005, 1.0);
  sim.grains.add({0.0, 0.0}, 0.005, mass);
  const std::size_t flying = sim.grains.add({0.0101, 0.0}, 0.005, mass);
  sim.grains.vx[flying] = 20.0;
  const double rate = 0.1;  // the probe's "loading" rate, m/s
  const SceneProbe probe{[&] { return rate * sim.time(); }, [] { return 0.0; }, {}};
  const fs::path out = fresh_test_folder("scene_run");
  SceneRunOptions o = quiet_options(out, 0.01);
  o.dt = 1e-5;
  const SceneRunResult r = run_scene(sim, probe, o, "test");
  EXPECT_EQ(r.exit_code, 0) << r.message;
  EXPECT_GT(sim.grains.x[flying], 1.9);
  EXPECT_EQ(data_rows(out / "load.csv"), 20);
  fs::remove_all(out);
}

TEST(SceneRunHealth, BlowUpStopsWithExitThreeAndKeepsTheRowsWritten) {
  // A compressed pair stepped at ten times its stability limit: the energy grows without bound.
  Simulation sim(5e-4);
  sim.grain_contact.normal_law = NormalLaw::linear;
  const MassProperties mass = mass_properties(MassModel::sphere, 2000.0, 0.005, 1.0);
  sim.grains.add({0.0, 0.0}, 0.005, mass);
  sim.grains.add({0.0099, 0.0}, 0.005, mass);
  const SceneProbe probe{[&] { return sim.time(); }, [] { return 1.0; }, {}};
  const fs::path out = fresh_test_folder("scene_run");
  SceneRunOptions o = quiet_options(out, 1e-3);
  o.dt = 10.0 * 2.0 * std::sqrt(0.5 * mass.m / sim.grain_contact.k_n);
  const SceneRunResult r = run_scene(sim, probe, o, "test");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.message.find("unstable"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("recommends dt"), std::string::npos) << r.message;
  EXPECT_GE(data_rows(out / "load.csv"), 1);
  fs::remove_all(out);
}

namespace {

// Two 5 mm grains meeting at 0.1 m/s under gravity, 50 steps with dt from the estimate.
struct ScaledPair {
  Simulation sim{5e-4};
  SceneRunResult result;
};

void run_scaled_pair(ScaledPair& p, const fs::path& out, double mass_scale, double dt_safety,
                     bool float32_positions = false) {
  p.sim.grain_contact.normal_law = NormalLaw::linear;
  p.sim.grain_contact.c_theta = 0.4;  // Table I: far beyond what the scheme carries (clamped)
  const MassProperties mass = mass_properties(MassModel::sphere, 2000.0, 0.005, 1.0);
  p.sim.grains.add({0.0, 0.0}, 0.005, mass);
  const std::size_t b = p.sim.grains.add({0.01, 0.0}, 0.005, mass);
  p.sim.grains.vx[b] = -0.1;
  p.sim.body_force.magnitude = 9.81;
  const SceneProbe probe{[&] { return p.sim.time(); }, [] { return 1.0; }, {}};
  SceneRunOptions o = quiet_options(out, 1.0);
  o.steps = 50;
  o.mass_scale = mass_scale;
  o.dt_safety = dt_safety;
  o.float32_positions = float32_positions;
  p.result = run_scene(p.sim, probe, o, "test");
}

double run_json_number(const fs::path& out, const std::string& key) {
  return json_number_field(file_contents(out / "run.json"), key);
}

}  // namespace

TEST(SceneRunMassScale, GrowsTheStepAsItsSquareRootAndKeepsTheWeights) {
  const fs::path out = fresh_test_folder("scene_run_mass");
  ScaledPair plain, scaled;
  run_scaled_pair(plain, out / "plain", 1.0, 0.8);
  run_scaled_pair(scaled, out / "scaled", 4.0, 0.8);
  ASSERT_EQ(plain.result.exit_code, 0) << plain.result.message;
  ASSERT_EQ(scaled.result.exit_code, 0) << scaled.result.message;
  // The normal dashpot (0.4 N s/m, 0.1% of critical) shifts the limit off sqrt(4) = 2 by 1e-3.
  EXPECT_NEAR(scaled.result.dt / plain.result.dt, 2.0, 2e-3);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_DOUBLE_EQ(scaled.sim.grains.m[i], 4.0 * plain.sim.grains.m[i]);
    EXPECT_DOUBLE_EQ(scaled.sim.grains.I[i], 4.0 * plain.sim.grains.I[i]);
    EXPECT_DOUBLE_EQ(scaled.sim.grains.m[i] * scaled.sim.body_force.magnitude,
                     plain.sim.grains.m[i] * plain.sim.body_force.magnitude);
  }
  EXPECT_EQ(run_json_number(out / "scaled", "mass_scale"), 4.0);
  fs::remove_all(out);
}

TEST(SceneRunMomentClamp, ASmallerStepKeepsTheClampedDashpotOfTheDefaultStep) {
  // Below the default dt the clamp stays at the default's value: a lower --dt-safety refines
  // the same model. Above it the clamp must fall with dt to stay stable.
  const fs::path out = fresh_test_folder("scene_run_clamp");
  ScaledPair fine, standard, coarse;
  run_scaled_pair(fine, out / "fine", 1.0, 0.4);
  run_scaled_pair(standard, out / "standard", 1.0, kDefaultDtSafety);
  run_scaled_pair(coarse, out / "coarse", 1.0, 0.95);
  const double c_fine = run_json_number(out / "fine", "c_theta_used");
  const double c_standard = run_json_number(out / "standard", "c_theta_used");
  const double c_coarse = run_json_number(out / "coarse", "c_theta_used");
  EXPECT_LT(c_standard, 0.4);
  EXPECT_EQ(c_fine, c_standard);
  EXPECT_LT(c_coarse, c_standard);
  // Near the springs' own limit there is no room for the moment dashpot: it is switched off, not
  // left at Table I's 0.4 (which chatters at its cap and creates energy).
  ScaledPair at_limit;
  run_scaled_pair(at_limit, out / "limit", 1.0, 0.97);
  EXPECT_EQ(at_limit.result.exit_code, 0) << at_limit.result.message;
  EXPECT_EQ(run_json_number(out / "limit", "c_theta_used"), 0.0);
  fs::remove_all(out);
}

TEST(SceneRunFloat32Positions, LeavesEveryPositionAFloat) {
  const fs::path out = fresh_test_folder("scene_run_float");
  ScaledPair p;
  run_scaled_pair(p, out, 1.0, 0.8, true);
  ASSERT_EQ(p.result.exit_code, 0) << p.result.message;
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(static_cast<double>(static_cast<float>(p.sim.grains.x[i])), p.sim.grains.x[i]);
    EXPECT_EQ(static_cast<double>(static_cast<float>(p.sim.grains.y[i])), p.sim.grains.y[i]);
  }
  EXPECT_NE(p.sim.grains.y[0], 0.0);  // it moved (gravity), so rounding had work to do
  fs::remove_all(out);
}
