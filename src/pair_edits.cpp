#include "pair_edits.h"

#include <algorithm>
#include <stdexcept>

namespace rolldem {

void PairEdits::plan(const PairList& list, const PairList& lost, const PairList& added) {
  old_size_ = list.size();
  new_size_ = old_size_ - lost.size() + added.size();
  // Both searches go forwards: the keys looked for ascend.
  removed_.clear();
  auto from = list.begin();
  for (const PairKey& p : lost) {
    from = std::lower_bound(from, list.end(), p);
    if (from == list.end() || !(*from == p))
      throw std::logic_error("PairEdits::plan: a pair to remove is not in the list");
    append(removed_, static_cast<std::size_t>(from - list.begin()));
  }
  // An added pair's place after: the kept pairs below it, plus the added pairs before it.
  inserted_.clear();
  from = list.begin();
  std::size_t run = 0, removed_in_runs_before = 0;  // removed_[0, run) lie below
  for (std::size_t j = 0; j < added.size(); ++j) {
    from = std::lower_bound(from, list.end(), added[j]);
    if (from != list.end() && *from == added[j])
      throw std::logic_error("PairEdits::plan: a pair to add is in the list already");
    const auto below = static_cast<std::size_t>(from - list.begin());
    for (; run < removed_.size() && removed_[run].end <= below; ++run)
      removed_in_runs_before += removed_[run].end - removed_[run].begin;
    const std::size_t removed_below =
        removed_in_runs_before + (run < removed_.size() && removed_[run].begin < below
                                      ? below - removed_[run].begin
                                      : 0);
    append(inserted_, below - removed_below + j);
  }
  plan_moves();
}

void PairEdits::plan_between(const PairList& before, const PairList& after) {
  old_size_ = before.size();
  new_size_ = after.size();
  removed_.clear();
  inserted_.clear();
  std::size_t i = 0, j = 0;
  while (i < before.size() || j < after.size()) {
    if (j == after.size() || (i < before.size() && before[i] < after[j])) {
      append(removed_, i++);
    } else if (i == before.size() || after[j] < before[i]) {
      append(inserted_, j++);
    } else {
      ++i;
      ++j;
    }
  }
  plan_moves();
}

void PairEdits::clear() {
  old_size_ = new_size_ = 0;
  removed_.clear();
  inserted_.clear();
  moves_.clear();
}

void PairEdits::append(std::vector<Range>& ranges, std::size_t position) {
  const auto p = static_cast<std::uint32_t>(position);
  if (!ranges.empty() && ranges.back().end == p)
    ++ranges.back().end;
  else
    ranges.push_back({p, p + 1});
}

void PairEdits::plan_moves() {
  // The runs of kept entries between the edits, and where each goes.
  moves_.clear();
  towards_back_.clear();
  std::size_t old = 0, now = 0, r = 0, s = 0;
  while (old < old_size_) {
    if (r < removed_.size() && removed_[r].begin == old) {
      old = removed_[r++].end;
      continue;
    }
    if (s < inserted_.size() && inserted_[s].begin == now) {
      now = inserted_[s++].end;
      continue;
    }
    std::size_t count = old_size_ - old;
    if (r < removed_.size()) count = std::min<std::size_t>(count, removed_[r].begin - old);
    if (s < inserted_.size()) count = std::min<std::size_t>(count, inserted_[s].begin - now);
    if (now < old) moves_.push_back({old, now, count});
    if (now > old) towards_back_.push_back({old, now, count});
    old += count;
    now += count;
  }
  moves_.insert(moves_.end(), towards_back_.rbegin(), towards_back_.rend());
}

}  // namespace rolldem
