// The scene run loop: a grain thrown far out by physics keeps the run going, a blow-up stops
// it with exit code 3 and leaves the data written so far readable.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "scene_run.h"
#include "simulation.h"

using namespace rolldem;

namespace {

std::filesystem::path fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("rolldem-scene-run-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

SceneRunOptions quiet_options(const std::filesystem::path& out, double until) {
  SceneRunOptions o;
  o.out = out;
  o.until = until;
  o.pictures = false;
  o.progress = false;
  o.load_interval = until / 20.0;
  o.parameters_json = "{}";
  return o;
}

int data_rows(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  std::string line;
  int rows = -1;  // the header
  while (std::getline(in, line)) ++rows;
  return rows;
}

}  // namespace

TEST(SceneRun, GrainThrownFarWithItsOwnEnergyDoesNotStopTheRun) {
  // Two 5 mm grains 0.1 mm apart; one leaves at 20 m/s. By the end it is 2 m away, 100 times
  // the pair's size: far outside any fixed box around the assembly, but within what its
  // initial kinetic energy can carry it.
  Simulation sim(5e-4);
  const MassProperties mass = mass_properties(MassModel::sphere, 2000.0, 0.005, 1.0);
  sim.grains.add({0.0, 0.0}, 0.005, mass);
  const std::size_t flying = sim.grains.add({0.0101, 0.0}, 0.005, mass);
  sim.grains.vx[flying] = 20.0;
  const double rate = 0.1;  // the probe's "loading" rate, m/s
  const SceneProbe probe{[&] { return rate * sim.time(); }, [] { return 0.0; }};
  const auto out = fresh_dir("thrown");
  SceneRunOptions o = quiet_options(out, 0.01);
  o.dt = 1e-5;
  const SceneRunResult r = run_scene(sim, probe, o, "test");
  EXPECT_EQ(r.exit_code, 0) << r.message;
  EXPECT_GT(sim.grains.x[flying], 1.9);
  EXPECT_EQ(data_rows(out / "load.csv"), 20);
  std::filesystem::remove_all(out);
}

TEST(SceneRun, BlowUpStopsWithExitThreeAndKeepsTheRowsWritten) {
  // A compressed pair stepped at ten times its stability limit: the energy grows without bound.
  Simulation sim(5e-4);
  sim.grain_contact.normal_law = NormalLaw::linear;
  const MassProperties mass = mass_properties(MassModel::sphere, 2000.0, 0.005, 1.0);
  sim.grains.add({0.0, 0.0}, 0.005, mass);
  sim.grains.add({0.0099, 0.0}, 0.005, mass);
  const SceneProbe probe{[&] { return sim.time(); }, [] { return 1.0; }};
  const auto out = fresh_dir("blowup");
  SceneRunOptions o = quiet_options(out, 1e-3);
  o.dt = 10.0 * 2.0 * std::sqrt(0.5 * mass.m / sim.grain_contact.k_n);
  const SceneRunResult r = run_scene(sim, probe, o, "test");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.message.find("unstable"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("recommends dt"), std::string::npos) << r.message;
  EXPECT_GE(data_rows(out / "load.csv"), 1);
  std::filesystem::remove_all(out);
}
