#include "contact_store.h"

#include <limits>
#include <utility>

namespace rolldem {

void ContactStore::adopt(const std::vector<PairKey>& sorted_keys) {
  const std::vector<PairKey> previous = std::move(keys);
  keys = sorted_keys;
  follow_keys(previous);
}

void ContactStore::follow_keys(const std::vector<PairKey>& previous_keys) {
  scratch_.clear();
  scratch_.reserve(keys.size());
  ContactHistory fresh;
  fresh.u_n_prev = std::numeric_limits<double>::quiet_NaN();
  std::size_t old = 0;
  for (const PairKey& key : keys) {
    while (old < previous_keys.size() && previous_keys[old] < key) ++old;
    scratch_.push_back(old < previous_keys.size() && previous_keys[old] == key ? history[old]
                                                                               : fresh);
  }
  history.swap(scratch_);
}

}  // namespace rolldem
