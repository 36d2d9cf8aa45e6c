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
  void plan(const PairList& list, const PairList& lost, const PairList& added);
  // The edits that turn sorted, unique `before` into sorted, unique `after`. O(n).
  void plan_between(const PairList& before, const PairList& after);
  void clear();

  bool empty() const { return removed_.empty() && inserted_.empty(); }
  std::size_t old_size() const { return old_size_; }
  std::size_t new_size() const { return new_size_; }
  // Positions [begin, end), ascending and apart.
  struct Range {
    std::uint32_t begin, end;
    friend bool operator==(Range l, Range r) { return l.begin == r.begin && l.end == r.end; }
  };
  // The removed pairs' positions in the list before, and the inserted ones' in the list
  // after, as runs of consecutive positions: a full rebuild's edit of an empty list is one
  // run (a position each would be 4 bytes a pair, beside the 32 of its history).
  const std::vector<Range>& removed() const { return removed_; }
  const std::vector<Range>& inserted() const { return inserted_; }
  // Calls f(position) for each position of `runs`, ascending.
  template <class F>
  static void for_each_position(const std::vector<Range>& runs, F&& f) {
    for (const Range& r : runs)
      for (std::uint32_t c = r.begin; c < r.end; ++c) f(c);
  }
  // Calls f(position) for each inserted position, ascending (plan's added[j] is the j-th).
  template <class F>
  void for_each_inserted(F&& f) const {
    for_each_position(inserted_, f);
  }

  // Brings `v`, in the order of the list before (old_size() entries), into the order of the
  // list after: every kept entry moved to its new position, resized to new_size(). The entries
  // at the inserted positions are left as they were found, for the caller to fill.
  template <class T, class Allocator>
  void move_kept(std::vector<T, Allocator>& v) const {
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
  // Adds `position` to the runs, extending the last one where it follows it.
  static void append(std::vector<Range>& ranges, std::size_t position);

  std::size_t old_size_ = 0, new_size_ = 0;
  std::vector<Range> removed_, inserted_;
  // In an order that lets each run move in place: first the runs that move towards the front,
  // front first, then those that move towards the back, back first. The destinations are
  // disjoint and in the order of the sources, so a run's destination overlaps only its own
  // source (memmove) and the sources of runs already moved.
  std::vector<Move> moves_, towards_back_;
};

}  // namespace rolldem
