// The contact store: histories carried across a change of the candidate set.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <random>

#include "contact_store.h"
#include "simulation.h"

using namespace rolldem;

namespace {

ContactHistory marked(double tag) { return {tag, 2 * tag, 3 * tag, 4 * tag}; }

bool fresh(const ContactHistory& h) {
  return h.f_s == 0.0 && h.f_r == 0.0 && h.m_s == 0.0 && std::isnan(h.u_n_prev);
}

}  // namespace

TEST(ContactStore, AdoptKeepsNewAndDrops) {
  ContactStore store;
  const PairKey w0{2, PairKey::wall_bit | 0};
  store.adopt({{0, 1}, {0, 3}, {1, 2}, w0});
  ASSERT_EQ(store.size(), 4u);
  for (const ContactHistory& h : store.history.records()) EXPECT_TRUE(fresh(h));
  for (std::size_t c = 0; c < store.size(); ++c) store.history.set(c, marked(c + 1.0));

  // Keep (0,3) and the wall pair, drop (0,1) and (1,2), add (0,2) and (3,4).
  const PairList next{{0, 2}, {0, 3}, {2, PairKey::wall_bit | 0}, {3, 4}};
  store.adopt(next);
  ASSERT_EQ(store.size(), 4u);
  EXPECT_EQ(store.keys, next);
  EXPECT_TRUE(fresh(store.history.get(0))) << "new pair (0,2)";
  EXPECT_EQ(store.history.get(1).f_s, 2.0) << "(0,3) kept its history";
  EXPECT_EQ(store.history.get(1).u_n_prev, 8.0);
  EXPECT_EQ(store.history.get(2).m_s, 12.0) << "the wall pair kept its history";
  EXPECT_TRUE(fresh(store.history.get(3))) << "new pair (3,4)";
  // Removed pairs are gone: re-adding (0,1) gives a fresh history, not the old one.
  store.adopt({{0, 1}, {0, 3}});
  EXPECT_TRUE(fresh(store.history.get(0)));
  EXPECT_EQ(store.history.get(1).f_s, 2.0);
  store.adopt({});
  EXPECT_EQ(store.size(), 0u);
  EXPECT_TRUE(store.history.empty());
}

TEST(ContactStore, RandomAdoptionsAgainstAMap) {
  std::mt19937_64 rng(9);
  std::uniform_int_distribution<std::uint32_t> body(0, 40);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  ContactStore store;
  // The same changes as Simulation makes them: the broad phase's edits (PairEdits::plan, from
  // the pairs lost and added) applied to the keys and followed by the histories.
  ContactStore followed;
  std::map<std::uint64_t, ContactHistory> reference;
  double tag = 1.0;
  for (int round = 0; round < 300; ++round) {
    // Next candidate set: some of the present keys, plus new ones.
    PairList next;
    for (const PairKey& k : store.keys)
      if (unit(rng) < 0.8) next.push_back(k);
    for (int extra = 0; extra < 10; ++extra) {
      std::uint32_t a = body(rng), b = body(rng);
      if (unit(rng) < 0.2) {
        next.push_back({a, PairKey::wall_bit | (b % 4)});
      } else if (a != b) {
        next.push_back({std::min(a, b), std::max(a, b)});
      }
    }
    std::sort(next.begin(), next.end());
    next.erase(std::unique(next.begin(), next.end()), next.end());
    store.adopt(next);
    ASSERT_EQ(store.keys, next);
    ASSERT_EQ(store.history.size(), next.size());
    PairList lost, added;
    std::set_difference(followed.keys.begin(), followed.keys.end(), next.begin(), next.end(),
                        std::back_inserter(lost));
    std::set_difference(next.begin(), next.end(), followed.keys.begin(), followed.keys.end(),
                        std::back_inserter(added));
    PairEdits edits;
    edits.plan(followed.keys, lost, added);
    edits.move_kept(followed.keys);
    std::size_t j = 0;
    edits.for_each_inserted([&](std::uint32_t c) { followed.keys[c] = added[j++]; });
    ASSERT_EQ(followed.keys, next);
    followed.history.follow(edits);
    ASSERT_EQ(followed.history.size(), next.size());
    for (std::size_t c = 0; c < next.size(); ++c) {
      const ContactHistory f = followed.history.get(c), h = store.history.get(c);
      EXPECT_TRUE(f.f_s == h.f_s && f.f_r == h.f_r && f.m_s == h.m_s &&
                  (f.u_n_prev == h.u_n_prev || (std::isnan(f.u_n_prev) && std::isnan(h.u_n_prev))))
          << "round " << round << ", contact " << c;
    }
    std::map<std::uint64_t, ContactHistory> kept;
    for (std::size_t c = 0; c < store.size(); ++c) {
      const auto it = reference.find(next[c].packed());
      if (it == reference.end()) {
        EXPECT_TRUE(fresh(store.history.get(c))) << "round " << round;
      } else {
        EXPECT_EQ(store.history.get(c).f_s, it->second.f_s) << "round " << round;
        EXPECT_EQ(store.history.get(c).f_r, it->second.f_r);
        EXPECT_EQ(store.history.get(c).m_s, it->second.m_s);
        const double got = store.history.get(c).u_n_prev, want = it->second.u_n_prev;
        EXPECT_TRUE(got == want || (std::isnan(got) && std::isnan(want)));
      }
      // The force pass writes histories between adoptions.
      if (unit(rng) < 0.5) store.history.set(c, marked(tag++));
      kept[next[c].packed()] = store.history.get(c);
    }
    reference.swap(kept);
    followed.history = store.history;
  }
}

TEST(ContactStore, HistorySurvivesARebuildCausedElsewhere) {
  // A sticking contact loaded tangentially, and far away a grain that moves fast enough to
  // re-insert its box every step: the candidate list is rebuilt, the contact's spring carries on
  // exactly as in a run without the far grain.
  // Built in place: a Simulation holds a Box2D tree and must not be copied.
  auto build = [](Simulation& sim, bool with_far_grain) {
    ContactParams p;
    p.normal_law = NormalLaw::linear;
    p.c_n = p.c_s = p.c_r = p.c_theta = 0.0;
    p.mu_s = p.mu_r = 10.0;
    p.rolling_eccentricity = 1.0;
    sim.grain_contact = sim.wall_contact = p;
    const MassProperties m = mass_properties(MassModel::sphere, 2000.0, 0.005, 1.0);
    sim.grains.add({0.0, 0.0}, 0.005, m);
    sim.grains.add({0.0, 0.00999}, 0.005, m);
    sim.grains.held[0] = hold_all;
    sim.grains.held[1] = hold_all;
    sim.grains.vx[1] = 0.01;  // prescribed shear: f_s grows every step
    if (with_far_grain) {
      sim.grains.add({1.0, 1.0}, 0.005, m);
      // 5e-4 m a step: five skins, beyond the 4 its swept box covers (BroadPhase::
      // set_sweep_time), so a re-insertion every step.
      sim.grains.vx[2] = 500.0;
    }
    sim.dt = 1e-6;
  };
  Simulation alone(1e-4), busy(1e-4);
  build(alone, false);
  build(busy, true);
  int rebuilds = 0;
  for (int step = 0; step < 200; ++step) {
    alone.step();
    busy.step();
    rebuilds += busy.last_step().pairs_rebuilt;
  }
  EXPECT_GT(rebuilds, 150);
  ASSERT_GE(alone.contacts().size(), 1u);
  const auto find = [](const ContactStore& s, PairKey k) {
    for (std::size_t c = 0; c < s.size(); ++c)
      if (s.keys[c] == k) return s.history.get(c);
    ADD_FAILURE() << "pair missing";
    return ContactHistory{};
  };
  const ContactHistory a = find(alone.contacts(), {0, 1});
  const ContactHistory b = find(busy.contacts(), {0, 1});
  EXPECT_NE(a.f_s, 0.0);
  EXPECT_EQ(a.f_s, b.f_s);
  EXPECT_EQ(a.f_r, b.f_r);
  EXPECT_EQ(a.m_s, b.m_s);
  EXPECT_EQ(a.u_n_prev, b.u_n_prev);
  // The spring built up over all 200 steps (none lost to a rebuild): k_s times the slip, the
  // slip per step being (r_A + r_B)/d times the tangential relative displacement v dt.
  EXPECT_NEAR(std::abs(a.f_s), 1e8 * (0.01 / 0.00999) * 0.01 * 1e-6 * 200, 1e-3 * std::abs(a.f_s));
}
