// The fixed order in which eight terms are added where a vector of eight adds them: slot k with
// k + 4, those sums k with k + 2, then the two. Defined once, so that the force pass's energy
// terms (energy_batch_sum) and the leapfrog's work sums have one order whatever the build.
#pragma once

namespace rolldem {

// v: anything indexable by 0..7 (an array, or a vector-extension type by reference).
template <class Eight>
[[gnu::always_inline]] inline double tree_sum8(const Eight& v) {
  return ((v[0] + v[4]) + (v[2] + v[6])) + ((v[1] + v[5]) + (v[3] + v[7]));
}

}  // namespace rolldem
