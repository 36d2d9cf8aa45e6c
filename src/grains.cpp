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
  x.push_back(position.x);
  y.push_back(position.y);
  theta.push_back(0.0);
  vx.push_back(0.0);
  vy.push_back(0.0);
  omega.push_back(0.0);
  r.push_back(radius);
  m.push_back(mass.m);
  I.push_back(mass.I);
  held.push_back(hold_none);
  fx.push_back(0.0);
  fy.push_back(0.0);
  moment.push_back(0.0);
  if (has_external_loads())
    for (auto* v : {&fx_ext, &fy_ext, &moment_ext}) v->push_back(0.0);
  return x.size() - 1;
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
  for (auto* v : {&x, &y, &theta, &vx, &vy, &omega, &r, &m, &I, &fx, &fy, &moment}) v->reserve(n);
  if (has_external_loads())
    for (auto* v : {&fx_ext, &fy_ext, &moment_ext}) v->reserve(n);
  held.reserve(n);
}

void Grains::clear_loads() {
  std::fill(fx.begin(), fx.end(), 0.0);
  std::fill(fy.begin(), fy.end(), 0.0);
  std::fill(moment.begin(), moment.end(), 0.0);
}

}  // namespace rolldem
