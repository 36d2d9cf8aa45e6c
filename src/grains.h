// Grain state of record, double precision (MODEL.md section 1).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "aligned_vector.h"
#include "grain_loads.h"
#include "grain_records.h"
#include "vec2.h"

namespace rolldem {

enum class MassModel : std::uint8_t {
  sphere,  // m = 4/3 pi r^3 rho, I = 2/5 m r^2 (what the paper's dt implies; default)
  disk,    // m = rho pi r^2 t,   I = 1/2 m r^2
};

struct MassProperties {
  double m = 0.0;  // kg
  double I = 0.0;  // kg m^2
};
// rho in kg/m^3, r in m, thickness in m (disk model only).
MassProperties mass_properties(MassModel model, double rho, double r, double thickness);

// Degrees of freedom whose velocity is prescribed rather than integrated.
enum HeldDof : std::uint8_t {
  hold_none = 0,
  hold_x = 1,
  hold_y = 2,
  hold_theta = 4,
  hold_all = hold_x | hold_y | hold_theta,
};

// The fields x, y, vx, vy, omega, r, theta and m live in the grains' records (grain_records.h:
// one 64-byte record a grain, read and written through GrainRecordFields' fields like arrays),
// the loads fx, fy and moment in their load records (grain_loads.h: 32 bytes a grain, likewise);
// the others are arrays, each on a cache line (aligned_vector.h).
struct Grains : GrainRecordFields, GrainLoadFields {
  // State at the current step n (positions, theta) and half step n - 1/2 (velocities,
  // leapfrog): x, y, theta in m, m, rad; vx, vy, omega in m/s, m/s, rad/s; r in m, m in kg (the
  // records).
  AlignedVector<double> I;           // kg m^2
  AlignedVector<std::uint8_t> held;  // HeldDof bits
  // (The loads of the step are GrainLoadFields' fx, fy and moment, N, N, N m: contact forces
  // accumulate there, then external ones are added.)
  // Constant external loads per grain (an applied force or moment): all three empty while no
  // grain has one, so that a scene without them neither stores nor streams them (24 B a grain;
  // the 1e6 panel's step 5% faster, docs/benchmarks.md session 15); else one a grain.
  AlignedVector<double> fx_ext, fy_ext, moment_ext;  // N, N, N m

  std::size_t size() const { return x.size(); }
  bool has_external_loads() const { return !fx_ext.empty(); }
  // Sets grain i's constant external load, first giving every grain one (zero) if none had.
  void set_external_load(std::size_t i, Vec2 force, double applied_moment);
  // Whether the three external load arrays are all empty or all one a grain (they are public:
  // a caller, or a file read, may have resized one); check_external_loads throws
  // std::logic_error unless they are.
  bool external_loads_consistent() const;
  void check_external_loads() const;
  // Adds a grain at rest; returns its index.
  std::size_t add(Vec2 position, double radius, MassProperties mass);
  void reserve(std::size_t n);
  // Sets the record fields from arrays of one value a grain each (a checkpoint's), giving the
  // grains that many records; throws std::invalid_argument unless all eight have one length.
  void assign_records(const std::vector<double>& x, const std::vector<double>& y,
                      const std::vector<double>& vx, const std::vector<double>& vy,
                      const std::vector<double>& omega, const std::vector<double>& r,
                      const std::vector<double>& theta, const std::vector<double>& m);
  // Sets the loads from arrays of one value a grain each (a checkpoint's); throws
  // std::invalid_argument unless each has one a grain.
  void assign_loads(const std::vector<double>& fx, const std::vector<double>& fy,
                    const std::vector<double>& moment);
  void clear_loads();
};

}  // namespace rolldem
