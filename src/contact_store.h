// Contact history in a flat store keyed by the pair, sorted by (a, b) for locality and for a
// deterministic order. A history lives while its pair is a candidate; the law clears it when
// the contact opens.
#pragma once

#include <cstddef>
#include <vector>

#include "aligned_vector.h"
#include "contact_law.h"
#include "pair_edits.h"
#include "pair_key.h"

namespace rolldem {

// The histories of a store's contacts as one array per field (ContactHistory's), so that the
// force pass's lanes read and write consecutive contacts' values with one vector load or store
// each (contact_batch.h) instead of picking them out of interleaved records.
struct ContactHistories {
  // Each on a cache line (aligned_vector.h): a batch's 16 values are two whole lines.
  AlignedVector<double> f_s;       // sliding spring force, N
  AlignedVector<double> f_r;       // rolling-force spring, N
  AlignedVector<double> m_s;       // rolling-moment spring, N m
  AlignedVector<double> u_n_prev;  // overlap at the previous step, m (NaN: unknown)

  std::size_t size() const { return f_s.size(); }
  bool empty() const { return f_s.empty(); }
  ContactHistory get(std::size_t c) const { return {f_s[c], f_r[c], m_s[c], u_n_prev[c]}; }
  void set(std::size_t c, const ContactHistory& h) {
    f_s[c] = h.f_s;
    f_r[c] = h.f_r;
    m_s[c] = h.m_s;
    u_n_prev[c] = h.u_n_prev;
  }
  void push_back(const ContactHistory& h);
  void clear();
  void reserve(std::size_t n);
  // Follows the pair list through `edits`: kept records moved with their pairs, fresh ones
  // (ContactStore::fresh) for the pairs inserted.
  void follow(const PairEdits& edits);
  // As records, in the store's order (checkpoints keep this form), and back.
  std::vector<ContactHistory> records() const;
  void assign(const std::vector<ContactHistory>& records);
};

struct ContactStore {
  PairList keys;  // on a cache line (pair_key.h)
  ContactHistories history;

  // A new pair's history: no spring force, and a previous overlap unknown (NaN), which the
  // force pass fills from the motion.
  static ContactHistory fresh();
  // Replaces the candidate set by `sorted_keys`, keeping the histories of pairs in both.
  void adopt(const PairList& sorted_keys);
  std::size_t size() const { return keys.size(); }
};

}  // namespace rolldem
