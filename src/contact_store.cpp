#include "contact_store.h"

#include <limits>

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

void ContactHistories::follow(const PairEdits& edits) {
  edits.move_kept(f_s);
  edits.move_kept(f_r);
  edits.move_kept(m_s);
  edits.move_kept(u_n_prev);
  const ContactHistory h = ContactStore::fresh();
  edits.for_each_inserted([&](std::uint32_t c) { set(c, h); });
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

ContactHistory ContactStore::fresh() {
  ContactHistory h;
  h.u_n_prev = std::numeric_limits<double>::quiet_NaN();
  return h;
}

void ContactStore::adopt(const PairList& sorted_keys) {
  PairEdits edits;
  edits.plan_between(keys, sorted_keys);
  keys = sorted_keys;
  history.follow(edits);
}

}  // namespace rolldem
