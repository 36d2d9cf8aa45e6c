// Checkpoints: a simulation written at step n and read into a freshly built one continues bit
// for bit as the original does (grains, walls, plates, contacts and their histories, broad
// phase, ledger, clock); a file that is not a checkpoint of this version, or is damaged, is
// refused with a message that says so.
#include <gtest/gtest.h>

#include <string>

#include "checkpoint.h"
#include "panel.h"
#include "state_digest.h"

using namespace rolldem;
using namespace rolldem::testing_support;

namespace {

// The L.G. panel, loaded fast (1 m/s) with a small skin (0.1 mm, 50 steps of the plate), so
// that the pair list is rebuilt along the run.
struct LoadedPanel {
  Simulation sim{1e-4};
  LoadedPanel() {
    PanelDef def;
    def.grains = PanelGrains::large;
    def.rate = 1.0;
    def.contact.c_theta = 1e-3;
    build_panel(sim, def);
    sim.dt = 2e-6;
  }
};

std::string checkpoint_of(const Simulation& sim) {
  CheckpointWriter w;
  write_simulation(w, sim);
  return w.file();
}

void read_into(const std::string& file, Simulation& sim) {
  CheckpointReader r(file, "test.ckpt");
  read_simulation(r, sim);
  r.finish();
}

// The message a damaged or foreign file gets.
std::string refusal(const std::string& file) {
  LoadedPanel fresh;
  try {
    read_into(file, fresh.sim);
  } catch (const CheckpointError& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace

TEST(Checkpoint, RestoredSimulationContinuesBitForBit) {
  LoadedPanel original;
  original.sim.run(150);
  const std::string file = checkpoint_of(original.sim);
  LoadedPanel restored;
  read_into(file, restored.sim);
  EXPECT_EQ(digests(original.sim), digests(restored.sim)) << "the state read back";
  const std::int64_t rebuilt_before = original.sim.broad_phase().reinsertions();
  original.sim.run(150);
  restored.sim.run(150);
  EXPECT_GT(original.sim.broad_phase().reinsertions(), rebuilt_before)
      << "the test must cross re-insertions";
  const Digests want = digests(original.sim), got = digests(restored.sim);
  ASSERT_EQ(want.size(), got.size());
  for (std::size_t k = 0; k < want.size(); ++k)
    EXPECT_EQ(want[k].second, got[k].second) << want[k].first << " differs after the restart";
  EXPECT_EQ(checkpoint_of(original.sim), checkpoint_of(restored.sim));
}

// A grain's external load (Grains keeps the arrays only once one is set) is read back into a
// simulation that had none, and acts there as in the original.
TEST(Checkpoint, ExternalLoadsAreReadBackIntoASimulationWithout) {
  LoadedPanel original;
  original.sim.grains.set_external_load(5, {2e3, -1e3}, 0.5);
  original.sim.run(20);
  LoadedPanel restored;
  ASSERT_FALSE(restored.sim.grains.has_external_loads());
  read_into(checkpoint_of(original.sim), restored.sim);
  ASSERT_TRUE(restored.sim.grains.has_external_loads());
  EXPECT_EQ(restored.sim.grains.fx_ext, original.sim.grains.fx_ext);
  EXPECT_EQ(restored.sim.grains.moment_ext, original.sim.grains.moment_ext);
  original.sim.run(20);
  restored.sim.run(20);
  EXPECT_EQ(digests(original.sim), digests(restored.sim));
  LoadedPanel without;
  without.sim.run(40);
  EXPECT_NE(digests(without.sim), digests(original.sim)) << "the load must act";
}

TEST(Checkpoint, RefusesAFileThatIsNotACheckpoint) {
  EXPECT_EQ(refusal("t,x\n0,1\n"), "test.ckpt: not a rolldem checkpoint (no RDEMCKPT magic)");
  EXPECT_EQ(refusal(""), "test.ckpt: not a rolldem checkpoint (no RDEMCKPT magic)");
}

TEST(Checkpoint, RefusesAnotherFormatVersion) {
  LoadedPanel panel;
  std::string file = checkpoint_of(panel.sim);
  file[8] = static_cast<char>(kCheckpointVersion + 1);
  EXPECT_EQ(refusal(file), "test.ckpt: checkpoint format version " +
                               std::to_string(kCheckpointVersion + 1) +
                               ", this rolldem reads version " + std::to_string(kCheckpointVersion));
}

TEST(Checkpoint, RefusesATruncatedFile) {
  LoadedPanel panel;
  const std::string file = checkpoint_of(panel.sim);
  for (std::size_t keep : {file.size() - 1, file.size() / 2, std::size_t{21}, std::size_t{12}})
    EXPECT_NE(refusal(file.substr(0, keep)).find("truncated"), std::string::npos) << keep;
}

TEST(Checkpoint, RefusesACorruptedByte) {
  LoadedPanel panel;
  panel.sim.run(20);
  const std::string file = checkpoint_of(panel.sim);
  for (std::size_t at : {std::size_t{30}, file.size() / 3, file.size() - 9, file.size() - 1}) {
    std::string damaged = file;
    damaged[at] = static_cast<char>(damaged[at] ^ 0x10);
    EXPECT_EQ(refusal(damaged), "test.ckpt: corrupted: checksum mismatch") << at;
  }
  std::string longer = file + "x";
  EXPECT_NE(refusal(longer).find("corrupted"), std::string::npos);
}

TEST(Checkpoint, RefusesTheCheckpointOfAnotherScene) {
  Simulation pair(1e-3);
  pair.grains.add({0.0, 0.0}, 0.005, {1.0, 1.0});
  pair.dt = 1e-6;
  EXPECT_EQ(refusal(checkpoint_of(pair)),
            "test.ckpt: holds 1 grains and 0 walls, this scene 1225 and 2 (or another "
            "broad-phase skin)");
}
