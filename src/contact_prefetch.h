// Software prefetch for a pass over the contact store too large for the caches: the force pass
// and tools/wavefront_probe.cpp ask for the same lines, the same distance ahead.
#pragma once

#include <cstddef>

#include "contact_batch.h"
#include "contact_store.h"
#include "grains.h"
#include "pair_key.h"

namespace rolldem {

// The force pass's phase 1 (force_pass.cpp) reads ~20 arrays at once (the contacts' keys and
// four histories, A's and B's grains), more streams than the hardware's prefetchers follow: a
// store too large for the caches asks for the lines of its keys and histories kPrefetchAhead
// contacts ahead of the batch (4 KiB in each array), and for the grains of the contact
// kPrefetchGrainsAhead ahead (its key is in by then).
// On a store that fits the caches the requests only cost (asked for always, they cost the dense
// panel's 14552 contacts 3.5%); from 3e5 contacts on they gain, the more the slower the host's
// memory is at the time. Measured (docs/benchmarks.md, session 9).
constexpr std::size_t kPrefetchAhead = 512;        // contacts
constexpr std::size_t kPrefetchGrainsAhead = 256;  // contacts
constexpr std::size_t kPrefetchFrom = 131072;      // contacts in the store

// Asks for the lines of contacts [c, c + ContactBatch::kLanes) in the five arrays phase 1 reads:
// the keys (read only) and the histories (read, then written).
inline void prefetch_contacts(const PairKey* keys, const ContactHistories& h, std::size_t c) {
  constexpr std::size_t kBatch = ContactBatch::kLanes;
  static_assert(kBatch * sizeof(double) == 2 * 64 && kBatch * sizeof(PairKey) == 2 * 64);
  for (std::size_t line = 0; line < kBatch; line += 8) {
    __builtin_prefetch(keys + c + line);
    __builtin_prefetch(h.f_s.data() + c + line, 1);
    __builtin_prefetch(h.f_r.data() + c + line, 1);
    __builtin_prefetch(h.m_s.data() + c + line, 1);
    __builtin_prefetch(h.u_n_prev.data() + c + line, 1);
  }
}

// Asks for the lines of `key`'s grains in the arrays phase 1 reads (positions, velocities, radii)
// and writes (loads). A batch's 16 contacts have about five A grains, and B grains a row on: a
// line of each array, one contact a batch.
inline void prefetch_grains(const Grains& g, const double* fx, const double* fy,
                            const double* moment, PairKey key) {
  const bool wall = key.is_wall();
  for (const double* const read : {g.x.data(), g.y.data(), g.vx.data(), g.vy.data(),
                                   g.omega.data(), g.r.data()}) {
    __builtin_prefetch(read + key.a);
    if (!wall) __builtin_prefetch(read + key.b);
  }
  for (const double* const written : {fx, fy, moment}) {
    __builtin_prefetch(written + key.a, 1);
    if (!wall) __builtin_prefetch(written + key.b, 1);
  }
}

}  // namespace rolldem
