#include "contact_store.h"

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
  scratch_.clear();
  scratch_.reserve(keys.size());
  ContactHistory fresh;
  fresh.u_n_prev = std::numeric_limits<double>::quiet_NaN();
  std::size_t old = 0;
  for (const PairKey& key : keys) {
    while (old < previous_keys.size() && previous_keys[old] < key) ++old;
    scratch_.push_back(old < previous_keys.size() && previous_keys[old] == key ? history.get(old)
                                                                               : fresh);
  }
  history.swap(scratch_);
}

}  // namespace rolldem
