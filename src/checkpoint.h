// Checkpoints: a versioned binary file with a Simulation's whole state (and whatever a scene's
// run loop appends after it), from which a run continues bit for bit as if never stopped.
//
// File layout, little-endian:
//   "RDEMCKPT"            8 bytes, the magic
//   format version        u32 (kCheckpointVersion)
//   payload size          u64, bytes
//   payload               fields in a fixed order, each as its bytes in memory (IEEE doubles,
//                         integers); a vector or string is its length (u64), then its elements
//   checksum              u64, FNV-1a 64 of every byte before it
// A file with another magic or version, a wrong size or checksum is refused whole, before any
// field is read. The field order is the `io` functions below, shared by writing and reading,
// so the two cannot drift apart; a change of it must raise kCheckpointVersion.
#pragma once

#include <bit>
#include <concepts>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "nominal_strain.h"
#include "simulation.h"

namespace rolldem {

static_assert(std::endian::native == std::endian::little, "checkpoints are little-endian");

// 2: plate rolling, footings; 3: scene state; 4: the grains' external loads optional (empty when
// none: a version 3 reader would call such a file corrupted).
inline constexpr std::uint32_t kCheckpointVersion = 4;

// A checkpoint that cannot be used; what() names the file and the reason, on one line.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

template <typename T>
concept CheckpointScalar = std::is_arithmetic_v<T> || std::is_enum_v<T>;

// Appends fields to a payload: `w(a, b, c)` writes a, then b, then c.
class CheckpointWriter {
 public:
  template <typename... T>
  void operator()(const T&... values) {
    (field(values), ...);
  }
  // The whole file: header, payload, checksum.
  std::string file() const;

 private:
  template <CheckpointScalar T>
  void field(const T& v) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &v, sizeof(T));
    payload_.append(bytes, sizeof(T));
  }
  void field(const std::string& s) {
    field(static_cast<std::uint64_t>(s.size()));
    payload_ += s;
  }
  template <typename T, typename Allocator>
  void field(const std::vector<T, Allocator>& v) {
    field(static_cast<std::uint64_t>(v.size()));
    for (const T& e : v) field(e);
  }
  template <typename T>
    requires(!CheckpointScalar<T>)
  void field(const T& v) {
    io(*this, v);
  }

  std::string payload_;
};

// Reads the fields back in the same order: `r(a, b, c)`.
class CheckpointReader {
 public:
  // Checks magic, version, size and checksum of `file`; `name` (the path) heads every message.
  CheckpointReader(std::string file, std::string name);
  // Reads `path` whole first.
  static CheckpointReader open(const std::filesystem::path& path);

  template <typename... T>
  void operator()(T&... values) {
    (field(values), ...);
  }
  // Throws unless the payload has been read to its end exactly.
  void finish() const;
  // Throw CheckpointError "NAME: what" and "NAME: corrupted: what".
  [[noreturn]] void refuse(const std::string& what) const;
  [[noreturn]] void corrupted(const std::string& what) const;

 private:
  template <CheckpointScalar T>
  void field(T& v) {
    take(&v, sizeof(T));
  }
  void field(std::string& s) {
    s.resize(length());
    take(s.data(), s.size());
  }
  template <typename T, typename Allocator>
  void field(std::vector<T, Allocator>& v) {
    v.resize(length());
    for (T& e : v) field(e);
  }
  template <typename T>
    requires(!CheckpointScalar<T>)
  void field(T& v) {
    io(*this, v);
  }
  void take(void* out, std::size_t bytes);
  std::size_t length();  // a vector's or string's length, checked against the bytes left

  std::string file_, name_;
  std::size_t at_ = 0, end_ = 0;  // payload cursor and end, bytes into file_
};

// The field lists of the engine's types, for both directions (T is the type or const type).
template <typename T, typename U>
concept Same = std::same_as<std::remove_const_t<T>, U>;

template <typename A, Same<Vec2> T>
void io(A& a, T& v) {
  a(v.x, v.y);
}
// The record fields (grain_records.h) one array each, in the order the fields had as arrays:
// the file does not depend on how the grains are laid out in memory.
template <typename A, Same<Grains> T>
void io(A& a, T& g) {
  if constexpr (std::is_const_v<T>) {
    a(g.x.values(), g.y.values(), g.theta.values(), g.vx.values(), g.vy.values(), g.omega.values(),
      g.r.values(), g.m.values());
  } else {
    std::vector<double> x, y, theta, vx, vy, omega, r, m;
    a(x, y, theta, vx, vy, omega, r, m);
    for (const auto* v : {&y, &theta, &vx, &vy, &omega, &r, &m})
      if (v->size() != x.size()) a.corrupted("grain arrays of different lengths");
    g.assign_records(x, y, vx, vy, omega, r, theta, m);
  }
  // The loads (grain_loads.h) likewise.
  if constexpr (std::is_const_v<T>) {
    a(g.I, g.held, g.fx.values(), g.fy.values(), g.moment.values());
  } else {
    std::vector<double> fx, fy, moment;
    a(g.I, g.held, fx, fy, moment);
    if (fx.size() != g.size() || fy.size() != g.size() || moment.size() != g.size())
      a.corrupted("grain arrays of different lengths");
    g.assign_loads(fx, fy, moment);
  }
  a(g.fx_ext, g.fy_ext, g.moment_ext);
}
template <typename A, Same<Wall> T>
void io(A& a, T& w) {
  a(w.p0, w.p1, w.velocity, w.omega, w.pivot, w.theta, w.force, w.moment);
}
template <typename A, Same<ContactParams> T>
void io(A& a, T& p) {
  a(p.normal_law, p.k_n, p.c_n, p.k_s, p.c_s, p.mu_s, p.k_r, p.c_r, p.mu_r, p.k_theta, p.c_theta,
    p.rolling_eccentricity, p.rolling_force);
}
template <typename A, Same<BodyForce> T>
void io(A& a, T& f) {
  a(f.direction, f.magnitude, f.ramp_rate);
}
template <typename A, Same<PlateContact> T>
void io(A& a, T& c) {
  a(c.grain, c.side, c.spring, c.rolling_spring, c.moment_spring);
}
template <typename A, Same<PlateFriction> T>
void io(A& a, T& p) {
  a(p.law.k, p.law.c, p.mu, p.rolling_force.k, p.rolling_force.c, p.mu_r, p.rolling_mode,
    p.rolling.k, p.rolling.c, p.rolling_eccentricity, p.contacts);
}
template <typename A, Same<Footing> T>
void io(A& a, T& f) {
  a(f.wall, f.inertia);
}
template <typename A, Same<PairKey> T>
void io(A& a, T& k) {
  a(k.a, k.b);
}
template <typename A, Same<b2AABB> T>
void io(A& a, T& b) {
  a(b.lowerBound.x, b.lowerBound.y, b.upperBound.x, b.upperBound.y);
}
template <typename A, Same<ContactHistory> T>
void io(A& a, T& h) {
  a(h.f_s, h.f_r, h.m_s, h.u_n_prev);
}
template <typename A, Same<EnergyLedger> T>
void io(A& a, T& e) {
  a(e.kinetic, e.stored, e.dissipated, e.external_work, e.boundary_work, e.rolling_force_work);
}
template <typename A, Same<StepStats> T>
void io(A& a, T& s) {
  a(s.active_contacts, s.sliding_contacts, s.pairs_rebuilt, s.plate_load_top, s.plate_load_bottom);
}
template <typename A, Same<StabilityEstimate> T>
void io(A& a, T& e) {
  a(e.lambda_stiffness, e.lambda_damping, e.gershgorin_stiffness, e.dt_critical, e.dt_springs_only,
    e.dt_dashpots_only, e.dt_paper_eq38, e.lambda_damping_uncapped, e.dt_uncapped, e.limited_by);
}
template <typename A, Same<StrainReference> T>
void io(A& a, T& s) {
  a(s.a, s.b, s.d0, s.angle0);
}
template <typename A, Same<SimulationInternals> T>
void io(A& a, T& s) {
  a(s.broad_phase.grain_boxes, s.broad_phase.wall_boxes, s.broad_phase.pairs,
    s.broad_phase.reinsertions, s.history, s.ledger, s.last_step, s.time, s.steps);
}

// The whole state of `sim`: bodies, laws, plates, dt, broad phase, contacts, ledger, clock.
void write_simulation(CheckpointWriter& w, const Simulation& sim);
// Restores it into `sim`, which the scene has built with the same bodies (same counts and
// broad-phase skin, checked); throws CheckpointError.
void read_simulation(CheckpointReader& r, Simulation& sim);

}  // namespace rolldem
