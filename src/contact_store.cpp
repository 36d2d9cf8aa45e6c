#include "contact_store.h"

#include <limits>

namespace rolldem {

void ContactStore::adopt(const std::vector<PairKey>& sorted_keys) {
  scratch_.clear();
  scratch_.reserve(sorted_keys.size());
  ContactHistory fresh;
  fresh.u_n_prev = std::numeric_limits<double>::quiet_NaN();
  std::size_t old = 0;
  for (const PairKey& key : sorted_keys) {
    while (old < keys.size() && keys[old] < key) ++old;
    scratch_.push_back(old < keys.size() && keys[old] == key ? history[old] : fresh);
  }
  keys = sorted_keys;
  history.swap(scratch_);
}

}  // namespace rolldem
