#include "grains.h"

#include <numbers>
#include <stdexcept>

namespace rolldem {

MassProperties mass_properties(MassModel model, double rho, double r, double thickness) {
  MassProperties out;
  if (model == MassModel::sphere) {
    out.m = 4.0 / 3.0 * std::numbers::pi * r * r * r * rho;
    out.I = 0.4 * out.m * r * r;
  } else {
    out.m = rho * std::numbers::pi * r * r * thickness;
    out.I = 0.5 * out.m * r * r;
  }
  return out;
}

std::size_t Grains::add(Vec2 position, double radius, MassProperties mass) {
  const double record[kGrainRecordDoubles] = {position.x, position.y, 0.0, 0.0,
                                              0.0,        radius,     0.0, mass.m};
  static_assert(slot_x == 0 && slot_y == 1 && slot_vx == 2 && slot_vy == 3 && slot_omega == 4 &&
                slot_r == 5 && slot_theta == 6 && slot_m == 7);
  records.insert(records.end(), record, record + kGrainRecordDoubles);
  point_fields();
  I.push_back(mass.I);
  held.push_back(hold_none);
  load_records.insert(load_records.end(), kLoadRecordDoubles, 0.0);
  point_load_fields();
  if (has_external_loads())
    for (auto* v : {&fx_ext, &fy_ext, &moment_ext}) v->push_back(0.0);
  return size() - 1;
}

void Grains::assign_records(const std::vector<double>& x_, const std::vector<double>& y_,
                            const std::vector<double>& vx_, const std::vector<double>& vy_,
                            const std::vector<double>& omega_, const std::vector<double>& r_,
                            const std::vector<double>& theta_, const std::vector<double>& m_) {
  const std::size_t n = x_.size();
  for (const auto* v : {&y_, &vx_, &vy_, &omega_, &r_, &theta_, &m_})
    if (v->size() != n)
      throw std::invalid_argument("Grains::assign_records: fields of different lengths");
  records.assign(kGrainRecordDoubles * n, 0.0);
  point_fields();
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = x_[i], y[i] = y_[i], vx[i] = vx_[i], vy[i] = vy_[i];
    omega[i] = omega_[i], r[i] = r_[i], theta[i] = theta_[i], m[i] = m_[i];
  }
}

void Grains::assign_loads(const std::vector<double>& fx_, const std::vector<double>& fy_,
                          const std::vector<double>& moment_) {
  const std::size_t n = size();
  if (fx_.size() != n || fy_.size() != n || moment_.size() != n)
    throw std::invalid_argument("Grains::assign_loads: not one load a grain");
  load_records.assign(kLoadRecordDoubles * n, 0.0);
  point_load_fields();
  for (std::size_t i = 0; i < n; ++i) fx[i] = fx_[i], fy[i] = fy_[i], moment[i] = moment_[i];
}

void Grains::set_external_load(std::size_t i, Vec2 force, double applied_moment) {
  if (!has_external_loads())
    for (auto* v : {&fx_ext, &fy_ext, &moment_ext}) v->assign(size(), 0.0);
  fx_ext[i] = force.x;
  fy_ext[i] = force.y;
  moment_ext[i] = applied_moment;
}

bool Grains::external_loads_consistent() const {
  const std::size_t n = has_external_loads() ? size() : 0;
  return fx_ext.size() == n && fy_ext.size() == n && moment_ext.size() == n;
}

void Grains::check_external_loads() const {
  if (!external_loads_consistent())
    throw std::logic_error(
        "Grains::fx_ext, fy_ext and moment_ext must be all empty or all one load a grain");
}

void Grains::reserve(std::size_t n) {
  records.reserve(kGrainRecordDoubles * n);
  point_fields();
  load_records.reserve(kLoadRecordDoubles * n);
  point_load_fields();
  I.reserve(n);
  if (has_external_loads())
    for (auto* v : {&fx_ext, &fy_ext, &moment_ext}) v->reserve(n);
  held.reserve(n);
}

void Grains::clear_loads() { std::fill(load_records.begin(), load_records.end(), 0.0); }

}  // namespace rolldem
