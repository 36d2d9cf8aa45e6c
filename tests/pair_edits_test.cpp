// PairEdits: the in-place edits of a sorted pair list (and of the arrays kept in its order)
// against their definition, on random lists whose runs shift both ways.
#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "pair_edits.h"

using namespace rolldem;

namespace {

PairList difference(const PairList& l, const PairList& r) {
  PairList out;
  std::set_difference(l.begin(), l.end(), r.begin(), r.end(), std::back_inserter(out));
  return out;
}

// Both plans of before -> after give the same edits, and those edits carry an array of tags
// (one per pair, in the list's order) into the order of `after`.
void expect_edits(const PairList& before, const PairList& after, const std::string& where) {
  PairEdits between, planned;
  between.plan_between(before, after);
  planned.plan(before, difference(before, after), difference(after, before));
  ASSERT_EQ(between.removed(), planned.removed()) << where;
  ASSERT_EQ(between.inserted(), planned.inserted()) << where;
  ASSERT_EQ(between.new_size(), after.size()) << where;
  EXPECT_EQ(between.empty(), before == after) << where;
  std::vector<std::uint64_t> tags;
  for (const PairKey& p : before) tags.push_back(p.packed());
  planned.move_kept(tags);
  ASSERT_EQ(tags.size(), after.size()) << where;
  std::vector<std::uint32_t> inserted, want_inserted, removed, want_removed;
  planned.for_each_inserted([&](std::uint32_t c) { inserted.push_back(c); });
  for (std::uint32_t c = 0; c < after.size(); ++c) {
    if (!std::binary_search(before.begin(), before.end(), after[c]))
      want_inserted.push_back(c);
    else
      EXPECT_EQ(tags[c], after[c].packed()) << where << ": kept pair at " << c;
  }
  EXPECT_EQ(inserted, want_inserted) << where;
  for (std::uint32_t c = 0; c < before.size(); ++c)
    if (!std::binary_search(after.begin(), after.end(), before[c])) want_removed.push_back(c);
  PairEdits::for_each_position(planned.removed(), [&](std::uint32_t c) { removed.push_back(c); });
  EXPECT_EQ(removed, want_removed) << where;
  // The runs are maximal: apart from each other.
  for (const auto* runs : {&planned.removed(), &planned.inserted()})
    for (std::size_t k = 1; k < runs->size(); ++k)
      EXPECT_LT((*runs)[k - 1].end, (*runs)[k].begin) << where;
}

PairList random_list(std::mt19937_64& rng, std::size_t universe, double keep) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  PairList out;
  for (std::uint32_t a = 0; a < universe; ++a)
    for (std::uint32_t b = a + 1; b < a + 4; ++b)
      if (unit(rng) < keep) out.push_back({a, b});
  return out;
}

}  // namespace

TEST(PairEdits, RandomEditsAgainstTheirDefinition) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int round = 0; round < 400; ++round) {
    const PairList before = random_list(rng, 60, unit(rng));
    // A few changes (as a rebuild makes them) or many (as a full one does).
    const double change = round % 2 == 0 ? 0.05 : unit(rng);
    PairList after;
    for (const PairKey& p : before)
      if (unit(rng) >= change) after.push_back(p);
    const PairList extra = random_list(rng, 60, change);
    after.insert(after.end(), extra.begin(), extra.end());
    std::sort(after.begin(), after.end());
    after.erase(std::unique(after.begin(), after.end()), after.end());
    expect_edits(before, after, "round " + std::to_string(round));
    if (testing::Test::HasFailure()) return;
  }
}

TEST(PairEdits, EmptyAndWholeLists) {
  const PairList some{{0, 1}, {0, 2}, {1, PairKey::wall_bit}, {3, 4}};
  expect_edits({}, {}, "empty to empty");
  expect_edits({}, some, "empty to some");
  expect_edits(some, {}, "some to empty");
  expect_edits(some, some, "unchanged");
  expect_edits(some, {{0, 0}, {9, 9}}, "all replaced");
  // Runs shifting both ways: one pair out near the front, two in at the back, then the reverse.
  expect_edits({{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}, {5, 6}},
               {{1, 2}, {2, 3}, {3, 4}, {3, 5}, {4, 5}, {4, 6}, {5, 6}}, "front out, back in");
  expect_edits({{1, 2}, {2, 3}, {3, 4}, {3, 5}, {4, 5}, {4, 6}, {5, 6}},
               {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}, {5, 6}}, "front in, back out");
}

TEST(PairEdits, PlanRefusesEditsThatDoNotFitTheList) {
  const PairList list{{0, 1}, {0, 2}, {3, 4}};
  PairEdits edits;
  EXPECT_THROW(edits.plan(list, {{1, 2}}, {}), std::logic_error);  // not there to remove
  EXPECT_THROW(edits.plan(list, {}, {{0, 2}}), std::logic_error);  // there already
  EXPECT_NO_THROW(edits.plan(list, {{0, 2}}, {{1, 2}}));           // one out, one in
  using Runs = std::vector<PairEdits::Range>;
  EXPECT_EQ(edits.removed(), (Runs{{1, 2}}));
  EXPECT_EQ(edits.inserted(), (Runs{{1, 2}}));
  // An empty list filled: one run, whatever its length.
  edits.plan_between({}, list);
  EXPECT_EQ(edits.inserted(), (Runs{{0, 3}}));
}
