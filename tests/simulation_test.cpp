// Simulation-level properties: no heap allocation per step in the hot path; each thread count
// keeps its own cuts.
#include "simulation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cstring>
#include <new>
#include <random>
#include <utility>
#include <vector>

#include "hex_lattice.h"
#include "pair_key.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// Every form of new that a library may call takes its memory from malloc, so that the
// replaced delete's free() always matches (AddressSanitizer checks that it does). GCC's
// -Wmismatched-new-delete cannot see that these are the replacements and warns on free().
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(size ? size : 1);
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept {
  return operator new(size, tag);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
#pragma GCC diagnostic pop

using namespace rolldem;

namespace {

Simulation compressed_lattice(const ContactParams& p) {
  Simulation sim(5e-4);
  sim.grain_contact = sim.wall_contact = p;
  HexLatticeDef def;
  def.columns = 20;
  def.rows = 12;
  def.compression = 1e-4;
  def.hold_perimeter = true;
  add_hex_lattice(sim, def);
  // A little motion so that contacts slide and rotate.
  for (std::size_t i = 0; i < sim.grains.size(); ++i)
    if (!sim.grains.held[i]) sim.grains.omega[i] = (i % 7) - 3.0;
  sim.dt = 2e-7;
  return sim;
}

}  // namespace

TEST(Simulation, NoHeapAllocationPerStep) {
  // On 1 and 2 threads, with the plates' friction on the lowest grains (which the integrator's
  // threads apply) and without. On 2 threads the cuts may move (thread_balance.h): the step
  // after a move lays the blocks out anew, and its buffers may grow then; no other step
  // allocates.
  for (const bool plates : {false, true})
    for (const int threads : {1, 2}) {
      Simulation sim = compressed_lattice(ContactParams{});
      sim.threads = threads;
      for (std::size_t i = 0; plates && i < sim.grains.size(); ++i)
        if (sim.grains.y[i] < 0.006)
          sim.plates.contacts.push_back({static_cast<std::uint32_t>(i), -1});
      ASSERT_EQ(sim.plates.contacts.empty(), !plates);
      sim.run(50);  // the first steps build the pair list and size every buffer
      long allocated = 0;
      int relaid = 0;
      std::uint64_t cuts_before = sim.thread_balance().version();
      for (int s = 0; s < 500; ++s) {
        const std::uint64_t cuts = sim.thread_balance().version();  // (copies: allocates)
        const long before = g_allocations.load();
        sim.step();
        const long step_allocated = g_allocations.load() - before;
        if (cuts == cuts_before)
          allocated += step_allocated;
        else
          ++relaid;
        cuts_before = cuts;
      }
      EXPECT_EQ(allocated, 0) << "steps allocated on the heap, " << threads << " threads, plates "
                              << plates << " (" << relaid << " steps laid the blocks out anew)";
      EXPECT_GT(sim.last_step().active_contacts, 600u);
    }
}

TEST(Simulation, EachThreadCountKeepsItsOwnCuts) {
  Simulation sim = compressed_lattice(ContactParams{});
  sim.threads = 2;
  EXPECT_EQ(sim.thread_balance().threads(), 2);
  EXPECT_EQ(sim.thread_balance().version(), 0u) << "cuts other than even before a step on 2";
  // The cuts move once a window's timings predict a step 1% shorter (thread_balance.h): on two
  // threads of a shared machine, within a few windows.
  for (int window = 0; window < 40 && sim.thread_balance().version() == 0; ++window)
    sim.run(ThreadBalance::kWindow);
  if (sim.thread_balance().version() == 0)
    GTEST_SKIP() << "the two threads' timings never moved the cuts";
  const ThreadBalance two = sim.thread_balance();
  sim.threads = 1;
  sim.run(3);
  EXPECT_EQ(sim.thread_balance().threads(), 1);
  sim.threads = 2;
  const ThreadBalance again = sim.thread_balance();
  EXPECT_EQ(again.version(), two.version()) << "2 threads' cuts started afresh after 1 thread";
  for (int k = 0; k < 2; ++k) EXPECT_EQ(again.share(k), two.share(k));
}

TEST(Simulation, PlateContactsOutOfGrainOrderGiveTheSameMotion) {
  // The integrator's threads apply the plates' friction only to contacts listed in grain order
  // (Simulation::step); others are applied before the leapfrog, on the caller. Each of these
  // grains has one contact, so both orders move the grains the same, bit for bit, on 1 and 2
  // threads (the stats' sums are added in the contacts' order, which differs).
  const auto run = [](bool reversed, int threads) {
    Simulation sim = compressed_lattice(ContactParams{});
    sim.threads = threads;
    sim.plates.mu = 0.3;
    sim.plates.law = {1e5, 1.0};
    for (std::size_t i = 0; i < sim.grains.size(); ++i)
      if (sim.grains.y[i] < 0.006) {
        sim.grains.held[i] = hold_y;  // free to slide on the plate
        sim.grains.vx[i] = 0.01 * static_cast<double>(i % 5);
        sim.plates.contacts.push_back({static_cast<std::uint32_t>(i), -1});
      }
    if (reversed) std::reverse(sim.plates.contacts.begin(), sim.plates.contacts.end());
    EXPECT_EQ(plate_contacts_in_grain_order(sim.plates), !reversed);
    sim.run(200);
    std::vector<double> state;
    for (std::size_t i = 0; i < sim.grains.size(); ++i)
      for (double v : {sim.grains.x[i], sim.grains.vx[i], sim.grains.omega[i]}) state.push_back(v);
    return state;
  };
  const std::vector<double> want = run(false, 1);
  Simulation without = compressed_lattice(ContactParams{});
  for (std::size_t i = 0; i < without.grains.size(); ++i)
    if (without.grains.y[i] < 0.006) {
      without.grains.held[i] = hold_y;
      without.grains.vx[i] = 0.01 * static_cast<double>(i % 5);
    }
  without.run(200);
  std::size_t moved = 0;  // grains whose motion the plates' friction changed
  for (std::size_t i = 0; i < without.grains.size(); ++i)
    moved += without.grains.vx[i] != want[3 * i + 1];
  EXPECT_GT(moved, 10u) << "the plates' friction should change the motion";
  for (const bool reversed : {false, true})
    for (const int threads : {1, 2}) {
      const std::vector<double> got = run(reversed, threads);
      ASSERT_EQ(got.size(), want.size());
      EXPECT_EQ(std::memcmp(got.data(), want.data(), want.size() * sizeof(double)), 0)
          << (reversed ? "reversed, " : "in order, ") << threads << " threads";
    }
}

namespace {

// Grains about 5 mm in radius 0.1 mm apart in a closed box, one in ten flying at up to 20 m/s
// (a skin in ~10 steps), the others at up to 2: the pairs are rebuilt on some steps and not on
// most.
Simulation flying_grains() {
  Simulation sim(1e-4);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double side = 0.15;
  for (int row = 0; row < 12; ++row)
    for (int col = 0; col < 12; ++col) {
      const double r = 0.005 * (1.0 + 0.01 * unit(rng));
      const std::size_t i = sim.grains.add({0.0075 + 0.0101 * col, 0.0075 + 0.0101 * row}, r,
                                           mass_properties(MassModel::sphere, 2000.0, r, 1.0));
      const double speed = (i % 10 == 0) ? 20.0 : 2.0;
      sim.grains.vx[i] = speed * unit(rng);
      sim.grains.vy[i] = speed * unit(rng);
    }
  for (const auto& [p0, p1] : {std::pair<Vec2, Vec2>{{0, 0}, {side, 0}},
                               {{side, 0}, {side, side}},
                               {{side, side}, {0, side}},
                               {{0, side}, {0, 0}}}) {
    Wall w;
    w.p0 = p0;
    w.p1 = p1;
    w.pivot = p0;
    sim.walls.push_back(w);
  }
  sim.dt = 5e-7;
  return sim;
}

// The pairs of grains that touch now.
PairList touching_grains(const Grains& g) {
  PairList out;
  for (std::uint32_t i = 0; i < g.size(); ++i)
    for (std::uint32_t j = i + 1; j < g.size(); ++j) {
      const double dx = g.x[i] - g.x[j], dy = g.y[i] - g.y[j], reach = g.r[i] + g.r[j];
      if (dx * dx + dy * dy <= reach * reach) out.push_back({i, j});
    }
  return out;
}

}  // namespace

// The next step's box test runs in the leapfrog (GrainBoxCheck::any_outside); the step's pairs,
// built from the positions the step starts at, still hold every pair that touches there, on
// steps that take the leapfrog's answer and on steps that test again.
TEST(Simulation, TheLeapfrogsBoxTestNeverMissesATouchingPair) {
  for (const int threads : {1, 2}) {
    Simulation sim = flying_grains();
    sim.threads = threads;
    int rebuilt = 0, touching = 0;
    for (int s = 0; s < 1500; ++s) {
      const Grains& g = sim.grains;
      const PairList want = touching_grains(g);
      sim.step();
      rebuilt += sim.last_step().pairs_rebuilt;
      touching += static_cast<int>(want.size());
      const PairList& keys = sim.contacts().keys;
      for (const PairKey& p : want)
        ASSERT_TRUE(std::binary_search(keys.begin(), keys.end(), p))
            << "step " << s << ": touching pair " << p.a << "," << p.b << " not a candidate";
    }
    const std::int64_t taken = sim.broad_phase().box_tests_skipped();
    EXPECT_GT(rebuilt, 50) << "grains left their boxes on many steps";
    EXPECT_GT(taken, 1000) << "and many steps took the leapfrog's box test";
    EXPECT_GT(touching, 4000);
  }
}

// A grain moved by hand between two steps (a write to x, y or r marks the positions touched,
// grain_records.h) is tested again at the next step: here it lands on a grain it had no pair
// with, and the two push each other apart at once.
TEST(Simulation, AGrainMovedByHandBetweenStepsIsTestedAgain) {
  Simulation sim(1e-4);
  for (const double x : {0.0, 0.05})
    sim.grains.add({x, 0.0}, 0.005, mass_properties(MassModel::sphere, 2000.0, 0.005, 1.0));
  sim.dt = 1e-6;
  sim.run(10);
  ASSERT_TRUE(sim.contacts().keys.empty());
  ASSERT_GE(sim.broad_phase().box_tests_skipped(), 8) << "the steps took the leapfrog's test";
  EXPECT_FALSE(sim.grains.positions_touched);
  sim.grains.x[1] = 0.0099;  // 0.1 mm into grain 0
  EXPECT_TRUE(sim.grains.positions_touched);
  sim.step();
  ASSERT_EQ(sim.contacts().keys.size(), 1u);
  EXPECT_EQ(sim.last_step().active_contacts, 1u);
  EXPECT_LT(sim.grains.vx[0], 0.0);
  EXPECT_GT(sim.grains.vx[1], 0.0);
}
