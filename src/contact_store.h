// Contact history in a flat store keyed by the pair, sorted by (a, b) for locality and for a
// deterministic order. A history lives while its pair is a candidate; the law clears it when
// the contact opens.
#pragma once

#include <vector>

#include "broad_phase.h"
#include "contact_law.h"

namespace rolldem {

struct ContactStore {
  std::vector<PairKey> keys;
  std::vector<ContactHistory> history;

  // Replaces the candidate set by `sorted_keys`, keeping the histories of pairs in both.
  // A new pair's previous overlap is unknown (NaN): the force pass fills it from the motion.
  void adopt(const std::vector<PairKey>& sorted_keys);
  // The same when `keys` already holds the new candidates (sorted) and `previous_keys` the set
  // the histories belong to (Simulation: the broad phase updates `keys` in place).
  void follow_keys(const std::vector<PairKey>& previous_keys);
  std::size_t size() const { return keys.size(); }

 private:
  std::vector<ContactHistory> scratch_;
};

}  // namespace rolldem
