// The force pass's fast path: the grain-grain kinematics, law and load split of a batch of
// contacts, lane by lane in structure-of-arrays form so that the compiler runs the lanes in SIMD
// registers (8 doubles in an AVX-512 register). Every lane does the operations of the scalar
// functions it replaces (disk_disk_frame, contact_law, distribute_loads,
// rolling_force_excess_work), in the same order, with branches turned into selects, and the
// file is compiled without contracting a * b + c into one rounding (-ffp-contract=off): the
// results are the scalar path's bits on every instruction set. Lanes the fast path does not
// cover (a wall, an opening or clipped contact, an overlap beyond exp_small's series) are
// flagged for the scalar law.
#pragma once

#include <cstddef>
#include <cstdint>

#include "broad_phase.h"
#include "contact_law.h"
#include "contact_store.h"
#include "simd_level.h"

namespace rolldem {

// What the kernel works on, in place: a batch of consecutive contacts of the store (their keys
// and histories, ContactHistories' arrays from the batch's first contact) and the grains' records
// (grain_records.h; SI units). The lanes read their grains' records by index (the AVX-512 build
// loads a full batch's A and B records whole and transposes them) and load and store the
// histories as vectors: a fast lane's new history and an apart lane's cleared one are written
// back; every other lane's is left as it was, for the scalar law to read.
struct BatchInput {
  const PairKey* keys = nullptr;  // the batch's first contact's
  double *f_s = nullptr, *f_r = nullptr, *m_s = nullptr;  // N, N, N m
  double* u_n_prev = nullptr;                              // m
  const double* records = nullptr;  // kGrainRecordDoubles a grain, from grain 0
};

// The batch of `store` starting at contact `first`, over the grains `g`.
inline BatchInput batch_input(ContactStore& store, std::size_t first, const Grains& g) {
  ContactHistories& h = store.history;
  return {store.keys.data() + first, h.f_s.data() + first,      h.f_r.data() + first,
          h.m_s.data() + first,      h.u_n_prev.data() + first, g.records.data()};
}

// The kernel's results for a batch, a lane per contact.
struct ContactBatch {
  static constexpr std::size_t kLanes = 16;

  enum Status : std::int64_t {
    fast = 0,    // closed; the outputs below are the contact's results, its history written
    apart = 1,   // apart now and at the previous step: no law, the history cleared, no energy
    scalar = 2,  // run the scalar law (a wall; opening, clipped, first met; u_N/(r_A+r_B) >= 0.1;
                 // sliding, when the kernel ran without the sliding branches)
  };

  alignas(64) std::int64_t status[kLanes];
  // Fast lanes only: whether the sliding or the total cap binds (the law's `sliding`), the
  // energy terms (J; zero in apart lanes too), the loads on A and on B (N, N m; eq. 36 as
  // distribute_loads splits them).
  alignas(64) std::int64_t sliding[kLanes];
  alignas(64) double dissipated[kLanes], rolling_work[kLanes];
  alignas(64) double fa_x[kLanes], fa_y[kLanes], moment_a[kLanes];
  alignas(64) double fb_x[kLanes], fb_y[kLanes], moment_b[kLanes];
};

// The fast path for the grain-grain law `p` with mechanisms `m`, time step dt (s), on the build
// `level` (not scalar; best is resolved here), prepared once for a pass: the parameters as the
// lanes read them (1/dt taken once, as the scalar law does) and the build's entries.
class ContactKernel {
 public:
  struct Params {
    double dt, inv_dt;
    std::int64_t exponential;  // 0 or 1 (not bool: a flag as wide as the doubles vectorizes)
    bool paper;                // the rolling force's mode: a template argument of the lanes
    double k_n, c_n, k_s, c_s, mu_s, k_r, c_r, mu_r, k_theta, c_theta, eccentricity;
  };
  using Entry = void (*)(const BatchInput&, std::size_t, ContactBatch&, const Params&,
                         ContactMechanisms);

  ContactKernel(const ContactParams& p, ContactMechanisms m, double dt, SimdLevel level);
  // Runs the n <= ContactBatch::kLanes contacts of `in`. `sliding`: the lanes evaluate the
  // branches where the sliding cap or the total cap binds too; without (for a batch expected
  // to have no sliding contact: 8% faster on the dense panel, docs/benchmarks.md), a lane that
  // slides is left to the scalar law. Either way every result is the scalar path's.
  void operator()(const BatchInput& in, std::size_t n, ContactBatch& out,
                  bool sliding = true) const {
    (sliding ? with_sliding_ : without_sliding_)(in, n, out, params_, mechanisms_);
  }

 private:
  Params params_;
  ContactMechanisms mechanisms_;
  Entry with_sliding_, without_sliding_;
};

}  // namespace rolldem
