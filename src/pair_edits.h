// How a sorted candidate-pair list changes from one rebuild to the next, as edits applied in
// place to the list and to every array kept in its order (the contact histories): the
// positions of the pairs removed and inserted, and the runs of kept pairs between them that
// shift. A rebuild of the main job's ~12000 pairs changes ~8 of them (3.8 lost, 3.9 new, over
// the whole run): moving the shifted runs once each replaces three passes over the whole list
// (a compaction of the kept pairs, a merge, a matching of the histories by key).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <vector>

#include "pair_key.h"

namespace rolldem {

class PairEdits {
 public:
  // The edits that turn `list` (sorted, unique) into `list` without `lost` and with `added`
  // (both sorted, unique, and no pair in both). O((lost + added) log n). Throws
  // std::logic_error if a lost pair is not in `list` or an added one is.
  void plan(const std::vector<PairKey>& list, const std::vector<PairKey>& lost,
            const std::vector<PairKey>& added);
  // The edits that turn sorted, unique `before` into sorted, unique `after`. O(n).
  void plan_between(const std::vector<PairKey>& before, const std::vector<PairKey>& after);
  void clear();

  bool empty() const { return removed_.empty() && inserted_.empty(); }
  std::size_t old_size() const { return old_size_; }
  std::size_t new_size() const { return new_size_; }
  // Positions of the removed pairs in the list before, and of the inserted ones in the list
  // after, ascending (plan's added[j] goes to inserted()[j]).
  const std::vector<std::uint32_t>& removed() const { return removed_; }
  const std::vector<std::uint32_t>& inserted() const { return inserted_; }

  // Brings `v`, in the order of the list before (old_size() entries), into the order of the
  // list after: every kept entry moved to its new position, resized to new_size(). The entries
  // at inserted() are left as they were found, for the caller to fill.
  template <class T>
  void move_kept(std::vector<T>& v) const {
    static_assert(std::is_trivially_copyable_v<T>);
    if (new_size_ > old_size_) v.resize(new_size_);
    for (const Move& m : moves_)
      std::memmove(v.data() + m.to, v.data() + m.from, m.count * sizeof(T));
    if (new_size_ < old_size_) v.resize(new_size_);
  }

 private:
  // A run of kept entries: [from, from + count) before, [to, to + count) after.
  struct Move {
    std::size_t from, to, count;
  };
  void plan_moves();

  std::size_t old_size_ = 0, new_size_ = 0;
  std::vector<std::uint32_t> removed_, inserted_;
  // In an order that lets each run move in place: first the runs that move towards the front,
  // front first, then those that move towards the back, back first. The destinations are
  // disjoint and in the order of the sources, so a run's destination overlaps only its own
  // source (memmove) and the sources of runs already moved.
  std::vector<Move> moves_, towards_back_;
};

}  // namespace rolldem
