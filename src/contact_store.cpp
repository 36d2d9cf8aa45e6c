#include "contact_store.h"

#include <algorithm>
#include <limits>
#include <utility>

namespace rolldem {

void ContactHistories::push_back(const ContactHistory& h) {
  f_s.push_back(h.f_s);
  f_r.push_back(h.f_r);
  m_s.push_back(h.m_s);
  u_n_prev.push_back(h.u_n_prev);
}

void ContactHistories::clear() {
  f_s.clear();
  f_r.clear();
  m_s.clear();
  u_n_prev.clear();
}

void ContactHistories::reserve(std::size_t n) {
  f_s.reserve(n);
  f_r.reserve(n);
  m_s.reserve(n);
  u_n_prev.reserve(n);
}

void ContactHistories::resize(std::size_t n) {
  f_s.resize(n);
  f_r.resize(n);
  m_s.resize(n);
  u_n_prev.resize(n);
}

void ContactHistories::copy_from(const ContactHistories& from, std::size_t first,
                                 std::size_t count, std::size_t to) {
  std::copy_n(from.f_s.begin() + first, count, f_s.begin() + to);
  std::copy_n(from.f_r.begin() + first, count, f_r.begin() + to);
  std::copy_n(from.m_s.begin() + first, count, m_s.begin() + to);
  std::copy_n(from.u_n_prev.begin() + first, count, u_n_prev.begin() + to);
}

void ContactHistories::swap(ContactHistories& other) noexcept {
  f_s.swap(other.f_s);
  f_r.swap(other.f_r);
  m_s.swap(other.m_s);
  u_n_prev.swap(other.u_n_prev);
}

std::vector<ContactHistory> ContactHistories::records() const {
  std::vector<ContactHistory> out;
  out.reserve(size());
  for (std::size_t c = 0; c < size(); ++c) out.push_back(get(c));
  return out;
}

void ContactHistories::assign(const std::vector<ContactHistory>& records) {
  clear();
  reserve(records.size());
  for (const ContactHistory& h : records) push_back(h);
}

void ContactStore::adopt(const std::vector<PairKey>& sorted_keys) {
  const std::vector<PairKey> previous = std::move(keys);
  keys = sorted_keys;
  follow_keys(previous);
}

void ContactStore::follow_keys(const std::vector<PairKey>& previous_keys) {
  // Both lists are sorted and mostly the same pairs in the same order: the histories move as
  // runs of pairs in both, one copy a run and array, not as one record a pair (instrumented on
  // the panel's first 6 mm, where 18% of the steps rebuild: 51 us a rebuild of its 15200 pairs
  // that way, 24 us by runs).
  const std::size_t n = keys.size(), n_old = previous_keys.size();
  scratch_.resize(n);
  ContactHistory fresh;
  fresh.u_n_prev = std::numeric_limits<double>::quiet_NaN();
  std::size_t old = 0;
  for (std::size_t c = 0; c < n;) {
    while (old < n_old && previous_keys[old] < keys[c]) ++old;
    if (old == n_old || !(previous_keys[old] == keys[c])) {
      scratch_.set(c++, fresh);
      continue;
    }
    std::size_t run = 1;
    while (c + run < n && old + run < n_old && keys[c + run] == previous_keys[old + run]) ++run;
    scratch_.copy_from(history, old, run, c);
    c += run;
    old += run;
  }
  history.swap(scratch_);
}

}  // namespace rolldem
