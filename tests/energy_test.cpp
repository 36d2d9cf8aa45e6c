// Energy accounting's two sums (energy.h) against closed forms: the kinetic energy of the
// velocities as they are, and the springs' elastic energy over the closed contacts.
#include "energy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace rolldem;

TEST(KineticEnergy, TranslationAndRotationOfEveryGrain) {
  Grains g;
  g.add({0.0, 0.0}, 0.005, {2e-3, 3e-8});
  g.add({0.1, 0.0}, 0.01, {5e-3, 4e-7});
  g.vx[0] = 0.3, g.vx[1] = -1.0;
  g.vy[0] = 0.4, g.vy[1] = 0.0;
  g.omega[0] = 10.0, g.omega[1] = -2.0;
  // 1/2 m |v|^2 + 1/2 I omega^2 a grain.
  const double expected =
      0.5 * 2e-3 * 0.25 + 0.5 * 3e-8 * 100.0 + 0.5 * 5e-3 * 1.0 + 0.5 * 4e-7 * 4.0;
  EXPECT_NEAR(kinetic_energy(g), expected, 1e-18);
  EXPECT_EQ(kinetic_energy(Grains{}), 0.0);
}

TEST(StoredEnergy, EachClosedContactsFourSpringsWithItsOwnParameters) {
  Grains g;
  g.add({0.0, 0.0}, 0.005, {1.0, 1.0});
  g.add({0.0099, 0.0}, 0.004, {1.0, 1.0});
  g.add({0.0, 0.02}, 0.006, {1.0, 1.0});
  ContactParams grain_contact, wall_contact;
  grain_contact.normal_law = NormalLaw::linear;
  grain_contact.k_n = 2e6, grain_contact.k_s = 1e6, grain_contact.k_r = 4e5;
  grain_contact.k_theta = 2.5;
  wall_contact = grain_contact;
  wall_contact.normal_law = NormalLaw::exponential;
  wall_contact.k_n = 5e6, wall_contact.k_s = 3e6;
  wall_contact.k_r = 0.0;  // no rolling-force spring: its force stores nothing
  ContactStore store;
  const auto add = [&](PairKey key, ContactHistory h) {
    store.keys.push_back(key);
    store.history.push_back(h);
  };
  add({0, 1}, {0.5, -0.2, 1e-3, 1e-4});                                    // closed
  add({0, 2}, {9.0, 9.0, 9.0, -2e-4});                                     // a gap: nothing stored
  add({1, 2}, {9.0, 9.0, 9.0, std::numeric_limits<double>::quiet_NaN()});  // unknown: nothing
  add({2, PairKey::wall_bit | 0}, {1.5, 7.0, -2e-3, 3e-5});                // closed, on a wall
  // Linear normal spring: 1/2 k_n u^2; each tangential one: f^2 / 2k.
  const double grain_pair = 0.5 * 2e6 * 1e-8 + 0.25 / 2e6 + 0.04 / 8e5 + 1e-6 / 5.0;
  // The exponential law, k_N = k_n exp(u / R) with R = 2 r_A against a wall (eq. 35):
  // integral of k_n exp(v/R) v dv from 0 to u = k_n R^2 (1 + exp(x) (x - 1)), x = u / R, the
  // bracket written x exp(x) - expm1(x) so that it loses only ~x of its digits, not x^2.
  const double R = 2.0 * 0.006, u = 3e-5, x = u / R;
  const double wall_normal = 5e6 * R * R * (x * std::exp(x) - std::expm1(x));
  const double wall_pair = wall_normal + 2.25 / 6e6 + 4e-6 / 5.0;
  EXPECT_NEAR(stored_energy(store, g, grain_contact, wall_contact), grain_pair + wall_pair,
              1e-12 * (grain_pair + wall_pair));
}
