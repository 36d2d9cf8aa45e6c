#include "energy.h"

namespace rolldem {

double stored_energy(const ContactStore& store, const Grains& g, const ContactParams& pg,
                     const ContactParams& pw) {
  double sum = 0.0;
  for (std::size_t c = 0; c < store.size(); ++c) {
    const ContactHistory h = store.history.get(c);
    if (!(h.u_n_prev > 0.0)) continue;
    const PairKey key = store.keys[c];
    const ContactParams& p = key.is_wall() ? pw : pg;
    const double radius_sum = key.is_wall() ? 2.0 * g.r[key.a] : g.r[key.a] + g.r[key.b];
    sum += normal_spring_energy(p.normal_law, p.k_n, h.u_n_prev, radius_sum) +
           spring_energy(h.f_s, p.k_s) + spring_energy(h.f_r, p.k_r) +
           spring_energy(h.m_s, p.k_theta);
  }
  return sum;
}

double kinetic_energy(const Grains& g) {
  double sum = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i)
    sum += 0.5 * (g.m[i] * (g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i]) + g.I[i] * g.omega[i] * g.omega[i]);
  return sum;
}

}  // namespace rolldem
