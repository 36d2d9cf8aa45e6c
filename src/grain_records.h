// The grains' records: the eight fields of a grain that the step streams, as one 64-byte record a
// grain (x, y, vx, vy, omega, r, theta, m), the state of record for them (Grains holds them; each
// field reads and writes like an array through a RecordField). The force pass loads a full
// batch's 16 A and 16 B records whole and transposes them in registers, where it otherwise
// gathered six fields from six arrays a grain; the leapfrog and the box test read as many
// grains' records as a register holds doubles and transpose them likewise (load_fields). One stream
// a grain instead of eight: this host's prefetchers follow ~14 streams at once (rolldem-stream),
// and the force pass read ~23 with the fields as arrays. Measured (docs/benchmarks.md, sessions 21,
// 22 and 24).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <iterator>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "aligned_vector.h"

namespace rolldem {

// A record's slots.
enum GrainSlot : std::size_t {
  slot_x = 0,      // m
  slot_y = 1,      // m
  slot_vx = 2,     // m/s (half step)
  slot_vy = 3,     // m/s (half step)
  slot_omega = 4,  // rad/s (half step)
  slot_r = 5,      // m
  slot_theta = 6,  // rad
  slot_m = 7,      // kg
};
constexpr std::size_t kGrainRecordDoubles = 8;
constexpr std::size_t kGrainRecordBytes = kGrainRecordDoubles * sizeof(double);

// Slot kSlot of n consecutive records of kRecordDoubles doubles, read and written like an array of
// n doubles (GrainRecordFields and GrainLoadFields, grain_loads.h, point their fields at their
// records whenever they move). kBoxField: a write access marks the positions touched (a grain
// record's x, y and r; see touch()).
template <std::size_t kSlot, std::size_t kRecordDoubles = kGrainRecordDoubles,
          bool kBoxField = kSlot == slot_x || kSlot == slot_y || kSlot == slot_r>
class RecordField {
 public:
  template <class T>
  class Iterator {
   public:
    using iterator_category = std::random_access_iterator_tag;
    using value_type = double;
    using difference_type = std::ptrdiff_t;
    using pointer = T*;
    using reference = T&;
    Iterator() = default;
    explicit Iterator(T* at) : at_(at) {}
    T& operator*() const { return *at_; }
    T& operator[](difference_type k) const { return at_[k * kStride]; }
    Iterator& operator++() { return *this += 1; }
    Iterator operator++(int) {
      Iterator was = *this;
      *this += 1;
      return was;
    }
    Iterator& operator--() { return *this -= 1; }
    Iterator operator--(int) {
      Iterator was = *this;
      *this -= 1;
      return was;
    }
    Iterator& operator+=(difference_type k) {
      at_ += k * kStride;
      return *this;
    }
    Iterator& operator-=(difference_type k) {
      at_ -= k * kStride;
      return *this;
    }
    friend Iterator operator+(Iterator i, difference_type k) { return i += k; }
    friend Iterator operator+(difference_type k, Iterator i) { return i += k; }
    friend Iterator operator-(Iterator i, difference_type k) { return i -= k; }
    friend difference_type operator-(Iterator a, Iterator b) { return (a.at_ - b.at_) / kStride; }
    friend bool operator==(Iterator a, Iterator b) { return a.at_ == b.at_; }
    friend auto operator<=>(Iterator a, Iterator b) { return a.at_ <=> b.at_; }

   private:
    static constexpr difference_type kStride = kRecordDoubles;
    T* at_ = nullptr;
  };

  RecordField() = default;
  // Not copied: a copy would read another object's records (GrainRecordFields copies those).
  RecordField(const RecordField&) = delete;
  RecordField& operator=(const RecordField&) = delete;
  // Sets every value, as many as there are records; throws std::invalid_argument otherwise.
  RecordField& operator=(std::initializer_list<double> values) {
    if (values.size() != size_)
      throw std::invalid_argument("RecordField: " + std::to_string(values.size()) + " values for " +
                                  std::to_string(size_) + " grains");
    std::size_t i = 0;
    for (double v : values) (*this)[i++] = v;
    return *this;
  }

  double& operator[](std::size_t i) {
    touch();
    return records_[kRecordDoubles * i + kSlot];
  }
  const double& operator[](std::size_t i) const { return records_[kRecordDoubles * i + kSlot]; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  double& back() { return (*this)[size_ - 1]; }
  const double& back() const { return (*this)[size_ - 1]; }
  Iterator<double> begin() {
    touch();
    return Iterator<double>(records_ + kSlot);
  }
  Iterator<double> end() { return begin() + static_cast<std::ptrdiff_t>(size_); }
  Iterator<const double> begin() const { return Iterator<const double>(records_ + kSlot); }
  Iterator<const double> end() const { return begin() + static_cast<std::ptrdiff_t>(size_); }
  // The values, as an array of their own.
  std::vector<double> values() const { return {begin(), end()}; }

 private:
  friend struct GrainRecordFields;
  friend struct GrainLoadFields;
  // `touched`: GrainRecordFields::positions_touched (read only where kBoxField).
  void point_at(double* records, std::size_t size, bool* touched) {
    records_ = records;
    size_ = size;
    touched_ = touched;
  }
  // Whatever may write a grain's box fields (x, y, r) marks the records' positions touched
  // (GrainRecordFields::positions_touched): a write access, not only a write.
  // Written only when clear, so that accesses on several threads leave its line shared.
  void touch() {
    if constexpr (kBoxField)
      if (!*touched_) *touched_ = true;
  }
  double* records_ = nullptr;
  std::size_t size_ = 0;
  bool* touched_ = nullptr;
};

// The records (kGrainRecordDoubles a grain, on a cache line: aligned_vector.h) and the fields
// that read them, copied and moved as one, so that the fields always point at their own
// records. Whatever changes `records` calls point_fields() after.
struct GrainRecordFields {
  AlignedVector<double> records;
  // Set by every write access to x, y or r through the fields (a non-const operator[], begin(),
  // back(), assignment) and by point_fields(); cleared only by Simulation, after the leapfrog
  // has tested every grain's box (broad_phase.h, BroadPhase::BoxTestKnown), so that
  // a grain moved by hand between two steps is always tested again.
  bool positions_touched = true;
  RecordField<slot_x> x;          // m
  RecordField<slot_y> y;          // m
  RecordField<slot_vx> vx;        // m/s (half step)
  RecordField<slot_vy> vy;        // m/s (half step)
  RecordField<slot_omega> omega;  // rad/s (half step)
  RecordField<slot_r> r;          // m
  RecordField<slot_theta> theta;  // rad
  RecordField<slot_m> m;          // kg

  GrainRecordFields() { point_fields(); }
  GrainRecordFields(const GrainRecordFields& other) : records(other.records) { point_fields(); }
  GrainRecordFields(GrainRecordFields&& other) noexcept : records(std::move(other.records)) {
    point_fields();
    other.point_fields();
  }
  GrainRecordFields& operator=(const GrainRecordFields& other) {
    records = other.records;
    point_fields();
    return *this;
  }
  GrainRecordFields& operator=(GrainRecordFields&& other) noexcept {
    records = std::move(other.records);
    point_fields();
    other.point_fields();
    return *this;
  }
  void point_fields() {
    const std::size_t n = records.size() / kGrainRecordDoubles;
    double* const at = records.data();
    bool* const touched = &positions_touched;
    x.point_at(at, n, touched), y.point_at(at, n, touched), vx.point_at(at, n, touched);
    vy.point_at(at, n, touched), omega.point_at(at, n, touched), r.point_at(at, n, touched);
    theta.point_at(at, n, touched), m.point_at(at, n, touched);
    positions_touched = true;
  }
};

// The 8 x 8 transpose of doubles, in[k][l] -> out[l][k], in three rounds of two-vector shuffles
// (pairs, then pairs of pairs, then halves). Its own inverse: it turns eight records into eight
// fields and eight fields into eight records. Vector values never cross a call that is not
// inlined (the builds pass them differently), hence always_inline.
typedef double EightDoubles __attribute__((vector_size(64)));
typedef std::int64_t EightIndices __attribute__((vector_size(64)));
[[gnu::always_inline]] inline void transpose8(const EightDoubles (&in)[8], EightDoubles (&out)[8]) {
  const EightIndices lo = {0, 8, 2, 10, 4, 12, 6, 14}, hi = {1, 9, 3, 11, 5, 13, 7, 15};
  const EightIndices lo2 = {0, 1, 8, 9, 4, 5, 12, 13}, hi2 = {2, 3, 10, 11, 6, 7, 14, 15};
  const EightIndices lo4 = {0, 1, 2, 3, 8, 9, 10, 11}, hi4 = {4, 5, 6, 7, 12, 13, 14, 15};
  EightDoubles pairs[8], quads[8];
  for (int p = 0; p < 4; ++p) {
    pairs[2 * p] = __builtin_shuffle(in[2 * p], in[2 * p + 1], lo);
    pairs[2 * p + 1] = __builtin_shuffle(in[2 * p], in[2 * p + 1], hi);
  }
  for (int q = 0; q < 2; ++q)
    for (int s = 0; s < 2; ++s) {
      quads[4 * q + s] = __builtin_shuffle(pairs[4 * q + s], pairs[4 * q + 2 + s], lo2);
      quads[4 * q + 2 + s] = __builtin_shuffle(pairs[4 * q + s], pairs[4 * q + 2 + s], hi2);
    }
  for (int k = 0; k < 4; ++k) {
    out[k] = __builtin_shuffle(quads[k], quads[4 + k], lo4);
    out[k + 4] = __builtin_shuffle(quads[k], quads[4 + k], hi4);
  }
}

// The fields of kWidth consecutive records, one vector of kWidth doubles a slot (fields[k][l]:
// slot k of record l), and back, for vectors of a build's register width (8 in the AVX-512
// build, 4 in the AVX2 one, 2 in the SSE2 one): eight records by transpose8; four by two 4 x 4
// transposes, of the records' first and second halves; two by the 2 x 2 transposes of their
// quarters. The leapfrog and the box test once took eight records at a time in every build,
// in vectors of eight: in 16 registers of four or two doubles their values spilled, the AVX2
// and SSE2 leapfrogs 15-16 ns a grain against 2.7 in the AVX-512 one (docs/benchmarks.md,
// session 25).
template <int kWidth>
struct FieldVectorOf {
  static_assert(kWidth == 2 || kWidth == 4 || kWidth == 8);
  typedef double type __attribute__((vector_size(8 * kWidth)));
};
template <int kWidth>
using FieldVector = typename FieldVectorOf<kWidth>::type;

// The vector (T a FieldVector) at p, unaligned, into v; and v to p. By reference: a vector wider
// than the registers of the build that compiles the call changes the calling convention (GCC's
// -Wpsabi note), though these are always inlined.
template <class T>
[[gnu::always_inline]] inline void load_vector(const double* p, T& v) {
  std::memcpy(&v, p, sizeof v);
}
template <class T>
[[gnu::always_inline]] inline void store_vector(double* p, const T& v) {
  std::memcpy(p, &v, sizeof v);
}

// The 4 x 4 transpose of rows[0..3], into rows (its own inverse).
[[gnu::always_inline]] inline void transpose4(FieldVector<4> (&rows)[4]) {
  typedef std::int64_t FourIndices __attribute__((vector_size(32)));
  const FourIndices lo = {0, 4, 2, 6}, hi = {1, 5, 3, 7};
  const FourIndices first = {0, 1, 4, 5}, second = {2, 3, 6, 7};
  const FieldVector<4> ab_lo = __builtin_shuffle(rows[0], rows[1], lo);
  const FieldVector<4> ab_hi = __builtin_shuffle(rows[0], rows[1], hi);
  const FieldVector<4> cd_lo = __builtin_shuffle(rows[2], rows[3], lo);
  const FieldVector<4> cd_hi = __builtin_shuffle(rows[2], rows[3], hi);
  rows[0] = __builtin_shuffle(ab_lo, cd_lo, first);
  rows[1] = __builtin_shuffle(ab_hi, cd_hi, first);
  rows[2] = __builtin_shuffle(ab_lo, cd_lo, second);
  rows[3] = __builtin_shuffle(ab_hi, cd_hi, second);
}

// The 2 x 2 transpose of a and b.
[[gnu::always_inline]] inline void transpose2(FieldVector<2>& a, FieldVector<2>& b) {
  typedef std::int64_t TwoIndices __attribute__((vector_size(16)));
  const TwoIndices lo = {0, 2}, hi = {1, 3};
  const FieldVector<2> first = __builtin_shuffle(a, b, lo);
  b = __builtin_shuffle(a, b, hi);
  a = first;
}

// The kWidth x kWidth transpose of `block`, in place.
template <int kWidth>
[[gnu::always_inline]] inline void transpose_block(FieldVector<kWidth> (&block)[kWidth]) {
  if constexpr (kWidth == 8) {
    FieldVector<8> out[8];
    transpose8(block, out);
#pragma GCC unroll 8
    for (int k = 0; k < 8; ++k) block[k] = out[k];
  } else if constexpr (kWidth == 4) {
    transpose4(block);
  } else {
    transpose2(block[0], block[1]);
  }
}

// The fields of the kWidth records records[0 .. kWidth - 1] (each kGrainRecordDoubles doubles,
// anywhere): for each block c of kWidth slots, the records' slots c kWidth .. (c + 1) kWidth - 1
// transposed into those fields. The force pass's kernel gathers a batch's grains so.
template <int kWidth>
[[gnu::always_inline]] inline void gather_fields(const double* const (&records)[kWidth],
                                                 FieldVector<kWidth> (&fields)[8]) {
#pragma GCC unroll 8
  for (int c = 0; c < 8 / kWidth; ++c) {
    FieldVector<kWidth> block[kWidth];
#pragma GCC unroll 8
    for (int k = 0; k < kWidth; ++k) load_vector(records[k] + kWidth * c, block[k]);
    transpose_block<kWidth>(block);
#pragma GCC unroll 8
    for (int k = 0; k < kWidth; ++k) fields[kWidth * c + k] = block[k];
  }
}
// The fields of the kWidth consecutive records at `records` (the leapfrog's, the box test's).
template <int kWidth>
[[gnu::always_inline]] inline void load_fields(const double* records,
                                               FieldVector<kWidth> (&fields)[8]) {
  const double* each[kWidth];
#pragma GCC unroll 8
  for (int k = 0; k < kWidth; ++k) each[k] = records + 8 * k;
  gather_fields<kWidth>(each, fields);
}
// `fields` written as the kWidth records at `records` (load_fields' inverse).
template <int kWidth>
[[gnu::always_inline]] inline void store_fields(double* records,
                                                const FieldVector<kWidth> (&fields)[8]) {
#pragma GCC unroll 8
  for (int c = 0; c < 8 / kWidth; ++c) {
    FieldVector<kWidth> block[kWidth];
#pragma GCC unroll 8
    for (int k = 0; k < kWidth; ++k) block[k] = fields[kWidth * c + k];
    transpose_block<kWidth>(block);
#pragma GCC unroll 8
    for (int k = 0; k < kWidth; ++k) store_vector(records + 8 * k + kWidth * c, block[k]);
  }
}

}  // namespace rolldem
