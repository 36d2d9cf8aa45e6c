// Digests of a simulation's state, part by part: equal digests mean equal bits (the
// determinism and the restart tests compare them).
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "bit_digest.h"
#include "simulation.h"

namespace rolldem::testing_support {

// A double's bits, to compare two values exactly (+0 and -0, NaNs' payloads apart).
inline std::uint64_t bits(double v) {
  std::uint64_t u;
  std::memcpy(&u, &v, sizeof u);
  return u;
}

using Digest = BitDigest;  // src/bit_digest.h

// One digest per part of the state, so that a failure says which part differs.
using Digests = std::vector<std::pair<std::string, std::uint64_t>>;

inline Digests digests(const Simulation& sim) {
  const Grains& g = sim.grains;
  Digests out;
  const auto field = [&](const char* name, const auto& v) {  // an array or a record field
    Digest d;
    d.add_all(v);
    out.emplace_back(name, d.value());
  };
  field("x", g.x);
  field("y", g.y);
  field("theta", g.theta);
  field("vx", g.vx);
  field("vy", g.vy);
  field("omega", g.omega);
  field("fx", g.fx);
  field("fy", g.fy);
  field("moment", g.moment);
  Digest keys, history;
  const ContactStore& store = sim.contacts();
  for (std::size_t c = 0; c < store.size(); ++c) {
    keys.add(store.keys[c].packed());
    const ContactHistory h = store.history.get(c);
    history.add(h.f_s);
    history.add(h.f_r);
    history.add(h.m_s);
    history.add(h.u_n_prev);
  }
  out.emplace_back("pair keys", keys.value());
  out.emplace_back("contact histories", history.value());
  Digest walls;
  for (const Wall& w : sim.walls) {
    walls.add(w.force);
    walls.add(w.moment);
  }
  out.emplace_back("wall reactions", walls.value());
  Digest bodies;
  for (const Wall& w : sim.walls)
    for (double v : {w.p0.x, w.p0.y, w.p1.x, w.p1.y, w.pivot.x, w.pivot.y, w.theta}) bodies.add(v);
  for (const PlateContact& c : sim.plates.contacts) bodies.add(c.spring);
  out.emplace_back("wall positions and plate springs", bodies.value());
  Digest clock;
  clock.add(sim.time());
  clock.add(sim.step_count());
  clock.add(sim.dt);
  clock.add(sim.broad_phase().reinsertions());
  out.emplace_back("clock and broad-phase count", clock.value());
  const EnergyLedger e = sim.energy();
  Digest ledger;
  for (double v : {e.kinetic, e.stored, e.dissipated, e.external_work, e.boundary_work,
                   e.rolling_force_work})
    ledger.add(v);
  ledger.add(sim.last_step().active_contacts);
  ledger.add(sim.last_step().sliding_contacts);
  out.emplace_back("energy ledger and counts", ledger.value());
  return out;
}

}  // namespace rolldem::testing_support
