// The measured stability limit (tools/study/stable_dt_search.h): the bisection on a known
// threshold, a one-spring system whose exact leapfrog limit is 2/omega, and a sticking lattice
// where it checks rolldem's estimate (src/stability.h) as the study does.
#include <gtest/gtest.h>

#include <cmath>

#include "stable_dt_search.h"

using namespace rolldem;

TEST(StableDtSearch, BisectsToTheToleranceAroundAThreshold) {
  const double threshold = 3.7e-6;  // s
  int calls = 0;
  auto trial = [&](double dt) {
    ++calls;
    TrialResult r;
    r.stable = dt <= threshold;
    r.steps_run = r.stable ? 100 : 7;
    return r;
  };
  for (double guess : {1e-7, 3.7e-6, 2e-5}) {
    calls = 0;
    const StableDtSearch s = search_stable_dt(trial, guess, 0.01);
    EXPECT_TRUE(s.bracketed);
    EXPECT_LE(s.dt_stable, threshold);
    EXPECT_GT(s.dt_unstable, threshold);
    EXPECT_LE(s.dt_unstable / s.dt_stable - 1.0, 0.01) << "guess " << guess;
    EXPECT_EQ(s.trials, calls);
    EXPECT_TRUE(s.at_stable.stable);
    EXPECT_EQ(s.at_stable.steps_run, 100);
  }
  // Never unstable within the bracketing range: reported, not invented.
  const StableDtSearch never = search_stable_dt([](double) { return TrialResult{}; }, 1e-6, 0.01, 1.5, 5);
  EXPECT_FALSE(never.bracketed);
  EXPECT_EQ(never.trials, 6);
}

namespace {

// Grain A (r 5 mm, sphere) turning in place on a held grain B of the same size, their contact
// sticking: du_s = r theta_A, so the sliding spring gives the moment -k_s r^2 theta_A and
// omega^2 = k_s r^2 / I_A. The geometry is frozen (positions held), so the system is linear
// at any amplitude and the leapfrog's limit is exactly 2 / omega.
std::unique_ptr<Simulation> turning_disk() {
  auto sim = std::make_unique<Simulation>(1e-3);
  const double r = 0.005;
  const MassProperties mass = mass_properties(MassModel::sphere, 2000.0, r, 1.0);
  sim->grains.add({0.0, 0.0}, r, mass);
  sim->grains.add({2.0 * r - 1e-6, 0.0}, r, mass);
  sim->grains.held[0] = hold_x | hold_y;
  sim->grains.held[1] = hold_all;
  sim->grains.omega[0] = 1.0;  // rad/s
  ContactParams p;
  p.normal_law = NormalLaw::linear;
  p.k_r = p.k_theta = 0.0;
  p.c_n = p.c_s = p.c_r = p.c_theta = 0.0;
  p.mu_s = 1e6;
  sim->grain_contact = sim->wall_contact = p;
  return sim;
}

}  // namespace

TEST(StableDtSearch, FindsTheExactLeapfrogLimitOfOneSpring) {
  const std::unique_ptr<Simulation> probe = turning_disk();
  const double omega = std::sqrt(probe->grain_contact.k_s * 0.005 * 0.005 / probe->grains.I[0]);
  const double exact = 2.0 / omega;  // s
  const BlowUpCriterion criterion;
  const StableDtSearch s = measure_stable_dt(turning_disk, {}, criterion, 0.5 * exact, 0.01);
  ASSERT_TRUE(s.bracketed);
  EXPECT_LE(s.dt_stable, exact);
  EXPECT_GT(s.dt_unstable, exact);
  EXPECT_LE(s.dt_unstable / s.dt_stable - 1.0, 0.01);
  // 0.2% inside the limit the run stays bounded (E within 2 E_in); 0.2% beyond it blows up.
  const TrialResult inside = run_trial(turning_disk, {}, 0.998 * exact, criterion);
  EXPECT_TRUE(inside.stable) << inside.why;
  EXPECT_LE(inside.energy_ratio, 2.0);
  const TrialResult beyond = run_trial(turning_disk, {}, 1.002 * exact, criterion);
  EXPECT_FALSE(beyond.stable);
  EXPECT_LT(beyond.steps_run, criterion.steps);
  // The configure callback runs before dt is set: here it lifts the spin kick, so nothing moves.
  const TrialResult still =
      run_trial(turning_disk, [](Simulation& sim) { sim.grains.omega[0] = 0.0; }, 1.1 * exact, criterion);
  EXPECT_TRUE(still.stable);
  // The estimate sees the same mode (raised by its 1% margin).
  const StabilityEstimate e = setup_estimate(*probe);
  EXPECT_NEAR(e.dt_critical, exact / std::sqrt(1.01), 1e-6 * exact);
}

TEST(StableDtSearch, EstimateIsSafeAndTightOnADampedStickingLattice) {
  // Table I's stiffnesses at k_s/k_n = 0.4 with the dashpots on and c_theta = 1e-3 N m s/rad:
  // the stiffest mode (uniform rotation) and the most damped one (counter-rotation) differ, the
  // case the estimate's combined Jury criterion is for.
  StickingLatticeDef def;
  def.columns = def.rows = 10;
  def.contact.normal_law = NormalLaw::linear;
  def.contact.c_theta = 1e-3;
  auto build = [&def] { return build_sticking_lattice(def); };
  const StabilityEstimate e = setup_estimate(*build());
  const StableDtSearch s = measure_stable_dt(build, {}, BlowUpCriterion{}, e.dt_critical, 0.01);
  ASSERT_TRUE(s.bracketed);
  EXPECT_GE(s.dt_stable, e.dt_critical) << "the estimate is above the measured limit";
  EXPECT_LE(s.dt_unstable, 1.1 * e.dt_critical) << "the estimate is more than 10% below the limit";
}
