// Time integration, MODEL.md section 5. Three schemes, one step each (h = dt, a^n = F^n/m + g):
//   leapfrog (default, central difference):  v^{n+1/2} = v^{n-1/2} + h a^n,  x^{n+1} = x^n + h v^{n+1/2}
//   velocity-verlet, kick-drift-kick:        v^n = v^{n-1/2} + h/2 a^n,  v^{n+1/2} = v^n + h/2 a^n,
//                                            x^{n+1} = x^n + h v^{n+1/2}
//   euler (forward/explicit):                x^{n+1} = x^n + h v^n,  v^{n+1} = v^n + h a^n
// The contact law is incremental (MODEL.md sections 2-3): the force pass of step n advances the
// tangential springs by the step's displacement and the dashpots see that displacement / h, so
// the velocity stored in Grains when the force pass runs must be (x^n - x^{n-1}) / h whatever the
// scheme. Hence:
//  - leapfrog and velocity Verlet store v^{n-1/2}; their dashpots see v^{n-1/2}, as in LAMMPS's
//    velocity Verlet (fix nve/sphere computes the forces after the first half kick and drift).
//    The two give the same positions up to rounding: Verlet's gain is the whole-step velocity
//    v^n, which its energy ledger books (below). A higher-order predictor-corrector is not
//    offered: its corrector moves the positions after the force pass has advanced the contact
//    springs, so the springs and the geometry would part.
//  - euler: while step n's force pass runs, Grains holds x^n and v^{n-1} (which moved x^{n-1} to
//    x^n: the displacement that pass sees). The step kicks v^{n-1} to v^n with the loads of step
//    n - 1 (Simulation keeps them), drifts x^{n+1} = x^n + h v^n and leaves F^n in Grains. With
//    w^n = v^{n-1}: w^{n+1} = w^n + h a^{n-1}, x^{n+1} = x^n + h w^{n+1}, the leapfrog with a force
//    one step old, unstable for any h on an undamped spring (|growth factor|^2 = 1 + (h omega)^2).
// Held degrees of freedom keep their prescribed velocity. The scheme is the grains': walls move
// as prescribed, and a footing's rotation keeps its own leapfrog (src/footing.h).
#pragma once

#include <cstddef>
#include <cstdint>

#include "grains.h"
#include "simd_level.h"
#include "thread_balance.h"
#include "vec2.h"

namespace rolldem {

enum class Integrator : std::uint8_t { leapfrog, velocity_verlet, euler };
// "leapfrog", "velocity-verlet", "euler": the names of the --integrator flag, run.json and CSVs.
const char* integrator_name(Integrator method);

// A body-force acceleration that ramps linearly from zero: |a(t)| = min(max, rate t), along
// `direction`; rate = 0 means the full value from the start (plain gravity).
struct BodyForce {
  Vec2 direction{0.0, -1.0};  // unit vector
  double magnitude = 0.0;     // final acceleration, m/s^2
  double ramp_rate = 0.0;     // growth rate, m/s^3 (0: constant)
  Vec2 at(double t) const;
};

// Energy bookkeeping of one step (J). The work is taken over the mean displacement of the step,
// (v_old + v_new) dt / 2, which is exactly what changes the kinetic energy of the kick.
struct StepWork {
  // leapfrog: (KE^{n-1/2} + KE^{n+1/2}) / 2; velocity-verlet: KE^n of the whole-step velocity;
  // euler: KE of the new velocity v^n (the ledger's stored energy is at x^n in all three).
  double kinetic_mean = 0.0;
  double external = 0.0;      // work of body forces and applied loads
  double boundary = 0.0;      // work of the supports of held degrees of freedom
};

// The loads one step kicks the velocities with, per grain (N, N, N m): load records, as
// Grains::load_records holds them (grain_loads.h); and the body-force acceleration (m/s^2); the
// grains' constant applied loads are added. contact_loads == nullptr: no kick at all (forward
// Euler's first step, which has no step before it).
struct KickLoads {
  const double* contact_loads = nullptr;
  Vec2 body_acceleration;
};

// What each thread of integrate_step does to the grains it advances just before it advances
// them: run(context, begin, end) with its grains [begin, end), which must touch no others.
// Simulation applies the plates' friction so: on the caller alone, between the force pass and
// the leapfrog, it took the main job's 2-thread step 1.8-2.1 us (docs/benchmarks.md, session 17).
struct BeforeAdvance {
  void (*run)(void* context, std::size_t begin, std::size_t end) = nullptr;
  void* context = nullptr;
};

// Called on each of integrate_step's threads once it has advanced a block of consecutive grains
// (at most kAfterAdvanceBlock, all of them that thread's): run(context, thread, first, count, x,
// y, r) with their new centres and their radii as arrays (element i - first for grain i), to
// read during the call only. Simulation runs the next step's box test so
// (GrainBoxCheck::any_outside), on the positions while they are in the core's registers and cache.
inline constexpr std::size_t kAfterAdvanceBlock = 64;  // grains
struct AfterAdvance {
  void (*run)(void* context, int thread, std::size_t first, std::size_t count, const double* x,
              const double* y, const double* r) = nullptr;
  void* context = nullptr;
};

// Advances every grain by one step of `method`, kicked by `kick`, on `threads` threads (1 to 64,
// thread_team.h), eight grains at a time in the build `simd` (simd_level.h). The grains are cut
// into kWorkChunks ranges that depend on the grain count alone (each but the last a whole
// number of groups of eight); each range sums its work in eight
// lanes (grain k of the range into lane k % 8, in order), the lanes in a fixed tree, and the
// ranges' sums are added in order, so every number is the same, bit for bit, for any thread
// count, build and cut of the ranges among the threads (`balance`'s when it is for `threads`
// threads, else even). Throws std::logic_error if the grains' external load arrays are neither
// empty nor one a grain (Grains::check_external_loads).
StepWork integrate_step(Integrator method, Grains& grains, const KickLoads& kick, double dt,
                        int threads = 1, SimdLevel simd = SimdLevel::best,
                        const ThreadBalance* balance = nullptr, BeforeAdvance before = {},
                        AfterAdvance after = {});
// The first grain that thread t (0 .. threads; t = threads: n) of `threads` advances in
// integrate_step with `balance`: whole work chunks, so a multiple of eight. The box test of the
// next step cuts the grains the same way (broad_phase.h), so each thread reads the positions
// that it wrote itself, in its core's cache.
std::size_t first_grain_advanced(const ThreadBalance* balance, int threads, int t, std::size_t n);

// The leapfrog kicked by grains.fx/fy/moment (the contact loads of the step) and the body force.
StepWork leapfrog_step(Grains& grains, Vec2 body_acceleration, double dt, int threads = 1);
inline constexpr int kWorkChunks = 64;

}  // namespace rolldem
