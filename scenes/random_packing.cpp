#include "random_packing.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

namespace rolldem {

namespace {

// Uniform grid of cells of at least `cell` on [0, w] x [0, h] (points outside are put in the
// border cells), with the points of each cell listed contiguously.
class CellGrid {
 public:
  void build(const std::vector<double>& x, const std::vector<double>& y, double cell, double w,
             double h) {
    nx_ = std::max(1, static_cast<int>(w / cell));
    ny_ = std::max(1, static_cast<int>(h / cell));
    cx_ = w / nx_;
    cy_ = h / ny_;
    const std::size_t n = x.size();
    cell_of_.resize(n);
    start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
      cell_of_[i] = index(x[i], y[i]);
      ++start_[cell_of_[i] + 1];
    }
    std::partial_sum(start_.begin(), start_.end(), start_.begin());
    items_.resize(n);
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) items_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  }
  int index(double x, double y) const {
    const int ix = std::clamp(static_cast<int>(std::floor(x / cx_)), 0, nx_ - 1);
    const int iy = std::clamp(static_cast<int>(std::floor(y / cy_)), 0, ny_ - 1);
    return iy * nx_ + ix;
  }
  // Calls fn(i, j) once for every pair of points in the same or adjacent cells, i first
  // (grouped by i, in the order of the cells).
  template <class Fn>
  void pairs(Fn&& fn) const {
    for (int iy = 0; iy < ny_; ++iy)
      for (int ix = 0; ix < nx_; ++ix) {
        const int c = iy * nx_ + ix;
        for (std::uint32_t p = start_[c]; p < start_[c + 1]; ++p) {
          const std::uint32_t i = items_[p];
          for (std::uint32_t q = p + 1; q < start_[c + 1]; ++q) fn(i, items_[q]);
          // Forward neighbours: right, and the three cells of the row above.
          const int forward[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
          for (const auto& d : forward) {
            const int jx = ix + d[0], jy = iy + d[1];
            if (jx < 0 || jx >= nx_ || jy >= ny_) continue;
            const int k = jy * nx_ + jx;
            for (std::uint32_t q = start_[k]; q < start_[k + 1]; ++q) fn(i, items_[q]);
          }
          fn(i, kEnd);
        }
      }
  }
  static constexpr std::uint32_t kEnd = 0xffffffffu;  // pairs(): the last pair of i was given

  // Calls fn(j) for every point j in the 3 x 3 cells around (x, y).
  template <class Fn>
  void around(double x, double y, Fn&& fn) const {
    const int c = index(x, y);
    const int ix = c % nx_, iy = c / nx_;
    for (int jy = std::max(0, iy - 1); jy <= std::min(ny_ - 1, iy + 1); ++jy)
      for (int jx = std::max(0, ix - 1); jx <= std::min(nx_ - 1, ix + 1); ++jx) {
        const int k = jy * nx_ + jx;
        for (std::uint32_t q = start_[k]; q < start_[k + 1]; ++q) fn(items_[q]);
      }
  }

 private:
  int nx_ = 1, ny_ = 1;
  double cx_ = 1.0, cy_ = 1.0;
  std::vector<int> cell_of_;
  std::vector<std::uint32_t> start_, items_;
};

// Soft disks in the box [0, W] x [0, H] (reduced units): harmonic repulsion of unit stiffness
// between grains and against the four sides, radii r_i scaled by s, unit masses.
class Packer {
 public:
  Packer(double w, double h, std::vector<double> radii, std::vector<double> x0,
         std::vector<double> y0)
      : x(std::move(x0)), y(std::move(y0)), r(std::move(radii)), right(w), w_(w), h_(h) {
    const std::size_t n = r.size();
    vx.assign(n, 0.0);
    vy.assign(n, 0.0);
    fx.assign(n, 0.0);
    fy.assign(n, 0.0);
    rmax_ = *std::max_element(r.begin(), r.end());
  }

  std::vector<double> x, y, r, vx, vy, fx, fy;
  double s = 1.0;        // radius scale
  double right;          // position of the right side (a piston in compact_sideways)
  double skin = 0.6;     // Verlet-list skin (reduced)
  double dUds = 0.0;     // derivative of the energy with respect to s, at the last forces()
  double push = 0.0;     // force of the grains on the right side, at the last forces()

  // FIRE minimisation of the energy over the positions, until every force is below ftol.
  void relax(int max_iterations, double ftol) { fire(max_iterations, ftol, Extra::none, 0.0); }

  // FIRE over the positions and s under the "pressure" p (the mean overlap held, in mean
  // radii): stops when the packing holds it (or after max_iterations). Returns s.
  double jam(double p, int max_iterations) {
    fire(max_iterations, 0.1 * p, Extra::scale, p);
    return s;
  }

  // FIRE over the positions and the right side, pushed in under the same kind of pressure
  // (s fixed): the packing is compacted sideways until it holds it. Returns the side's place.
  double compact_sideways(double p, int max_iterations) {
    fire(max_iterations, 0.1 * p, Extra::piston, p);
    return right;
  }

  // Velocity-Verlet molecular dynamics at temperature t (velocities rescaled to it every 10
  // steps), s going linearly from s_from to s_to; keeps its velocities for the next call.
  void anneal(long steps, double t, double s_from, double s_to, double dt, std::mt19937_64& rng,
              bool fresh_velocities) {
    const std::size_t n = r.size();
    if (fresh_velocities) {
      std::normal_distribution<double> normal(0.0, std::sqrt(t));
      for (std::size_t i = 0; i < n; ++i) {
        vx[i] = normal(rng);
        vy[i] = normal(rng);
      }
    }
    s = s_from;
    update_list();
    forces();
    for (long k = 1; k <= steps; ++k) {
      s = s_from + (s_to - s_from) * static_cast<double>(k) / static_cast<double>(steps);
      for (std::size_t i = 0; i < n; ++i) {
        vx[i] += 0.5 * dt * fx[i];
        vy[i] += 0.5 * dt * fy[i];
        x[i] += dt * vx[i];
        y[i] += dt * vy[i];
      }
      update_list();
      forces();
      double kinetic2 = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        vx[i] += 0.5 * dt * fx[i];
        vy[i] += 0.5 * dt * fy[i];
        kinetic2 += vx[i] * vx[i] + vy[i] * vy[i];
      }
      if (k % 10 == 0 && kinetic2 > 0.0) {
        const double scale = std::sqrt(2.0 * static_cast<double>(n) * t / kinetic2);
        for (std::size_t i = 0; i < n; ++i) {
          vx[i] *= scale;
          vy[i] *= scale;
        }
      }
    }
  }

  // The largest radius scale without overlap: min over pairs of d / (r_a + r_b) and over the
  // grains of (distance to a side) / r.
  double feasible_scale() const {
    CellGrid grid;
    grid.build(x, y, 2.0 * rmax_ * std::max(s, 1.0) + skin, w_, h_);
    double best2 = std::numeric_limits<double>::infinity();
    double wall = best2;
    for (std::size_t i = 0; i < r.size(); ++i) {
      wall = std::min({wall, x[i] / r[i], (right - x[i]) / r[i], y[i] / r[i], (h_ - y[i]) / r[i]});
      grid.around(x[i], y[i], [&](std::uint32_t j) {
        if (j <= i) return;
        const double dx = x[j] - x[i], dy = y[j] - y[i], sum = r[i] + r[j];
        best2 = std::min(best2, (dx * dx + dy * dy) / (sum * sum));
      });
    }
    return std::min(std::sqrt(best2), wall);
  }

 private:
  double w_, h_;
  double rmax_ = 0.0;
  // Half Verlet list: the neighbours of owners_[k] are neighbours_[start_[k] .. start_[k+1]),
  // each pair once; with the state it was built at.
  std::vector<std::uint32_t> owners_, start_, neighbours_;
  std::vector<double> x_built_, y_built_;
  double s_built_ = -1.0;

  void build_list() {
    const std::size_t n = r.size();
    CellGrid grid;
    grid.build(x, y, 2.0 * rmax_ * s + skin, w_, h_);
    owners_.clear();
    start_.assign(1, 0);
    if (neighbours_.size() < 16 * n) neighbours_.resize(16 * n);
    std::size_t count = 0;
    grid.pairs([&](std::uint32_t i, std::uint32_t j) {
      if (j == CellGrid::kEnd) {
        owners_.push_back(i);
        start_.push_back(static_cast<std::uint32_t>(count));
        return;
      }
      if (count == neighbours_.size()) neighbours_.resize(2 * count);
      const double dx = x[j] - x[i], dy = y[j] - y[i];
      const double cut = s * (r[i] + r[j]) + skin;
      // Branch-free append (the test is unpredictable): written always, kept if within reach.
      neighbours_[count] = j;
      count += dx * dx + dy * dy < cut * cut ? 1 : 0;
    });
    x_built_ = x;
    y_built_ = y;
    s_built_ = s;
  }

  // Rebuilds the list when a pair could have come within reach since it was built.
  void update_list() {
    if (s_built_ < 0.0) return build_list();
    // Two grains come closer by at most the sum of their displacements: the two largest.
    double first2 = 0.0, second2 = 0.0;
    for (std::size_t i = 0; i < r.size(); ++i) {
      const double dx = x[i] - x_built_[i], dy = y[i] - y_built_[i];
      const double d2 = dx * dx + dy * dy;
      if (d2 > second2) {
        if (d2 > first2) {
          second2 = first2;
          first2 = d2;
        } else {
          second2 = d2;
        }
      }
    }
    if (std::sqrt(first2) + std::sqrt(second2) + 2.0 * rmax_ * std::max(0.0, s - s_built_) >= skin)
      build_list();
  }

  // Forces of the contacts at the present positions and s; returns the energy.
  double forces() {
    std::fill(fx.begin(), fx.end(), 0.0);
    std::fill(fy.begin(), fy.end(), 0.0);
    double energy = 0.0, dUds_sum = 0.0, push_sum = 0.0;
    for (std::size_t k = 0; k < owners_.size(); ++k) {
      const std::uint32_t i = owners_[k];
      const double xi = x[i], yi = y[i], ri = r[i];
      double fxi = 0.0, fyi = 0.0;
      for (std::uint32_t q = start_[k]; q < start_[k + 1]; ++q) {
        const std::uint32_t j = neighbours_[q];
        const double dx = x[j] - xi, dy = y[j] - yi;
        const double sum = ri + r[j], reach = s * sum;
        const double d2 = dx * dx + dy * dy;
        // Branch-free max(reach - d, 0) (exact): whether a candidate pair touches is
        // unpredictable, and a mispredicted branch costs more than the arithmetic.
        const double d = std::sqrt(d2), gap = reach - d, overlap = 0.5 * (gap + std::abs(gap));
        energy += 0.5 * overlap * overlap;
        dUds_sum += overlap * sum;
        const double f = overlap / std::max(d, 1e-300);
        fxi -= f * dx;
        fyi -= f * dy;
        fx[j] += f * dx;
        fy[j] += f * dy;
      }
      // The four sides.
      const double reach = s * ri;
      double overlap;
      if ((overlap = reach - xi) > 0.0) { energy += 0.5 * overlap * overlap; dUds_sum += overlap * ri; fxi += overlap; }
      if ((overlap = xi + reach - right) > 0.0) { energy += 0.5 * overlap * overlap; dUds_sum += overlap * ri; fxi -= overlap; push_sum += overlap; }
      if ((overlap = reach - yi) > 0.0) { energy += 0.5 * overlap * overlap; dUds_sum += overlap * ri; fyi += overlap; }
      if ((overlap = yi + reach - h_) > 0.0) { energy += 0.5 * overlap * overlap; dUds_sum += overlap * ri; fyi -= overlap; }
      fx[i] += fxi;
      fy[i] += fyi;
    }
    dUds = dUds_sum;
    push = push_sum;
    return energy;
  }

  // The degree of freedom FIRE moves besides the positions.
  enum class Extra { none, scale, piston };

  // FIRE (Bitzek et al. 2006) with semi-implicit Euler steps. Extra::scale: s is one more
  // degree of freedom (mass 8 n) driven by 4 n p - dU/ds (so the contacts hold a mean overlap
  // of about p); Extra::piston: the right side is one (mass h), pushed in by h p / 2 (about p
  // on each of the h / 2 grains along it) against the grains' push.
  void fire(int max_iterations, double ftol, Extra extra, double p) {
    constexpr double dt_max = 0.5, f_inc = 1.1, f_dec = 0.5, alpha_start = 0.1, f_alpha = 0.99;
    constexpr int n_min = 5;
    const std::size_t n = r.size();
    const double drive = extra == Extra::scale ? 4.0 * static_cast<double>(n) * p : 0.5 * h_ * p;
    const double mass = extra == Extra::scale ? 8.0 * static_cast<double>(n) : h_;
    double& q = extra == Extra::piston ? right : s;  // the extra coordinate
    double dt = 0.05, alpha = alpha_start, vq = 0.0;
    int positive = 0;
    std::fill(vx.begin(), vx.end(), 0.0);
    std::fill(vy.begin(), vy.end(), 0.0);
    update_list();
    forces();
    for (int it = 0; it < max_iterations; ++it) {
      const double fq = extra == Extra::scale ? drive - dUds : extra == Extra::piston ? push - drive : 0.0;
      double power = vq * fq, v2 = mass * vq * vq, f2 = fq * fq / mass, fmax2 = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        const double fi2 = fx[i] * fx[i] + fy[i] * fy[i];
        fmax2 = std::max(fmax2, fi2);
        power += vx[i] * fx[i] + vy[i] * fy[i];
        v2 += vx[i] * vx[i] + vy[i] * vy[i];
        f2 += fi2;
      }
      if (fmax2 < ftol * ftol && (extra == Extra::none || (it > 100 && std::abs(fq) < 0.02 * drive)))
        break;
      if (power > 0.0) {
        const double mix = f2 > 0.0 ? alpha * std::sqrt(v2 / f2) : 0.0;
        for (std::size_t i = 0; i < n; ++i) {
          vx[i] = (1.0 - alpha) * vx[i] + mix * fx[i];
          vy[i] = (1.0 - alpha) * vy[i] + mix * fy[i];
        }
        vq = (1.0 - alpha) * vq + mix * fq / mass;
        if (++positive > n_min) {
          dt = std::min(dt * f_inc, dt_max);
          alpha *= f_alpha;
        }
      } else {
        positive = 0;
        dt *= f_dec;
        alpha = alpha_start;
        for (std::size_t i = 0; i < n; ++i) {
          x[i] -= 0.5 * dt * vx[i];
          y[i] -= 0.5 * dt * vy[i];
          vx[i] = vy[i] = 0.0;
        }
        q -= 0.5 * dt * vq;
        vq = 0.0;
      }
      for (std::size_t i = 0; i < n; ++i) {
        vx[i] += dt * fx[i];
        vy[i] += dt * fy[i];
        x[i] += dt * vx[i];
        y[i] += dt * vy[i];
      }
      if (extra != Extra::none) {
        vq += dt * fq / mass;
        q += dt * vq;
      }
      update_list();
      forces();
    }
    std::fill(vx.begin(), vx.end(), 0.0);
    std::fill(vy.begin(), vy.end(), 0.0);
  }
};

void check(const RandomPackingDef& def) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("random packing: " + what); };
  if (def.count < 1) fail("count must be >= 1");
  if (def.radii.empty()) fail("no radii");
  for (double r : def.radii)
    if (!(r > 0.0)) fail("radii must be > 0");
  if (!(def.width > 0.0) || !(def.height > 0.0)) fail("width and height must be > 0");
  const double rmax = *std::max_element(def.radii.begin(), def.radii.end());
  if (2.0 * rmax > std::min(def.width, def.height)) fail("a grain is larger than the rectangle");
  if (!(def.anneal_scale_start > 0.0) || !(def.anneal_scale_end > 0.0)) fail("anneal scales must be > 0");
  if (def.anneal_steps < 1 || def.extra_steps < 1 || def.max_rounds < 1) fail("steps and rounds must be >= 1");
  if (!(def.anneal_temperature >= 0.0) || !(def.jam_overlap > 0.0) || !(def.anneal_dt > 0.0))
    fail("anneal_temperature >= 0, anneal_dt > 0 and jam_overlap > 0 required");
  if (!(def.near_gap >= 0.0) || !(def.touch_tolerance >= 0.0)) fail("near_gap and touch_tolerance must be >= 0");
  // Largest possible fraction (all grains of the largest radius is not the bound, the hexagonal
  // packing is): beyond pi / sqrt(12) nothing fits.
  const double rmin = *std::min_element(def.radii.begin(), def.radii.end());
  const double least = def.count * std::numbers::pi * rmin * rmin / (def.width * def.height);
  if (least > std::numbers::pi / std::sqrt(12.0)) fail("the grains cannot fit in the rectangle");
}

// Moves the grains nearest the line y = 0 (bottom) or y = height (top) onto it where no
// neighbour is in the way.
void settle_on_plates(RandomPacking& p, double snap_fraction) {
  const std::size_t n = p.radii.size();
  const double rmax = *std::max_element(p.radii.begin(), p.radii.end());
  std::vector<double> x(n), y(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = p.centres[i].x;
    y[i] = p.centres[i].y;
  }
  for (int side = 0; side < 2; ++side) {
    std::vector<std::pair<double, std::uint32_t>> near;
    for (std::size_t i = 0; i < n; ++i) {
      const double gap = side == 0 ? y[i] - p.radii[i] : p.height - y[i] - p.radii[i];
      if (gap > 0.0 && gap < snap_fraction * p.radii[i])
        near.push_back({gap, static_cast<std::uint32_t>(i)});
    }
    std::sort(near.begin(), near.end());
    CellGrid grid;
    grid.build(x, y, 2.0 * rmax * (1.0 + snap_fraction), p.width, p.height);
    for (const auto& [gap, i] : near) {
      const double target = side == 0 ? p.radii[i] : p.height - p.radii[i];
      bool free = true;
      grid.around(x[i], y[i], [&](std::uint32_t j) {
        if (j == i || !free) return;
        const double dx = x[j] - x[i], dy = y[j] - target, sum = p.radii[i] + p.radii[j];
        if (dx * dx + dy * dy < sum * sum) free = false;
      });
      if (!free) continue;
      // Exactly on the line, never past it: y - r >= 0 and (height - y) - r >= 0 as computed.
      double yi = target;
      if (side == 0) {
        while (yi - p.radii[i] < 0.0) yi = std::nextafter(yi, p.height);
      } else {
        while (yi + p.radii[i] > p.height || p.height - yi - p.radii[i] < 0.0) yi = std::nextafter(yi, 0.0);
      }
      y[i] = yi;  // the grid still finds it: it moved less than the cell margin
    }
  }
  for (std::size_t i = 0; i < n; ++i) p.centres[i].y = y[i];
}

}  // namespace

void measure_random_packing(RandomPacking& p, double near_gap, double touch_tolerance) {
  const std::size_t n = p.radii.size();
  std::vector<double> x(n), y(n);
  double area = 0.0, rsum = 0.0, rmax = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = p.centres[i].x;
    y[i] = p.centres[i].y;
    area += std::numbers::pi * p.radii[i] * p.radii[i];
    rsum += p.radii[i];
    rmax = std::max(rmax, p.radii[i]);
  }
  p.solid_fraction = area / (p.width * p.height);
  const double near = near_gap * rsum / static_cast<double>(n);
  CellGrid grid;
  grid.build(x, y, 2.0 * rmax + near, p.width, p.height);
  std::vector<int> contacts(n, 0);
  p.near_pairs = 0;
  p.min_gap = std::numeric_limits<double>::infinity();
  p.min_wall_gap = p.min_gap;
  p.bottom.clear();
  p.top.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const double ri = p.radii[i];
    grid.around(x[i], y[i], [&](std::uint32_t j) {
      if (j <= i) return;
      const double dx = x[j] - x[i], dy = y[j] - y[i];
      const double gap = std::sqrt(dx * dx + dy * dy) - ri - p.radii[j];
      p.min_gap = std::min(p.min_gap, gap);
      if (gap < near) {
        ++p.near_pairs;
        ++contacts[i];
        ++contacts[j];
      }
    });
    const double sides[4] = {x[i] - ri, p.width - x[i] - ri, y[i] - ri, p.height - y[i] - ri};
    for (double gap : sides) {
      p.min_wall_gap = std::min(p.min_wall_gap, gap);
      if (gap < near) ++contacts[i];
    }
    if (sides[2] <= touch_tolerance) p.bottom.push_back(static_cast<std::uint32_t>(i));
    if (sides[3] <= touch_tolerance) p.top.push_back(static_cast<std::uint32_t>(i));
  }
  p.coordination = 2.0 * static_cast<double>(p.near_pairs) / static_cast<double>(n);
  p.rattlers = static_cast<std::size_t>(std::count_if(contacts.begin(), contacts.end(), [](int c) { return c < 2; }));
}

RandomPacking make_random_packing(const RandomPackingDef& def) {
  check(def);
  const std::size_t n = static_cast<std::size_t>(def.count);
  const std::size_t k = def.radii.size();
  std::mt19937_64 rng(def.seed);

  // 1. Radius classes, in the order of the draw.
  std::vector<std::size_t> cls(n);
  if (def.balanced) {
    std::vector<std::size_t> extra(k);
    std::iota(extra.begin(), extra.end(), std::size_t{0});
    std::shuffle(extra.begin(), extra.end(), rng);
    for (std::size_t i = 0; i < n; ++i) cls[i] = i < n - n % k ? i % k : extra[i - (n - n % k)];
    std::shuffle(cls.begin(), cls.end(), rng);
  } else {
    std::uniform_int_distribution<std::size_t> pick(0, k - 1);
    for (auto& c : cls) c = pick(rng);
  }

  // Reduced units: lengths over the mean of the radius values.
  const double unit = std::accumulate(def.radii.begin(), def.radii.end(), 0.0) / static_cast<double>(k);
  const double w = def.width / unit, h = def.height / unit;

  // 2. Random centres, then the grains numbered along the rows of a grid (memory locality).
  std::uniform_real_distribution<double> ux(0.0, w), uy(0.0, h);
  std::vector<double> x0(n), y0(n);
  for (std::size_t i = 0; i < n; ++i) {
    x0[i] = ux(rng);
    y0[i] = uy(rng);
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  {
    const double band = 2.0;  // rows of two mean radii
    auto key = [&](std::size_t i) {
      const double row = std::floor(y0[i] / band);
      return std::pair{row, std::fmod(row, 2.0) == 0.0 ? x0[i] : -x0[i]};
    };
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
  }
  std::vector<double> r(n), x(n), y(n);
  for (std::size_t q = 0; q < n; ++q) {
    r[q] = def.radii[cls[order[q]]] / unit;
    x[q] = x0[order[q]];
    y[q] = y0[order[q]];
  }
  Packer packer(w, h, r, x, y);
  packer.s = def.anneal_scale_start;
  packer.relax(20000, 1e-6);

  // 3.-5. Anneal, jam, and check at the true radii; anneal further if it does not fit.
  const double dt_md = def.anneal_dt;
  constexpr double fit_margin = 1e-7;  // relative clearance kept at the true radii
  RandomPacking out;
  double feasible = 0.0, jammed = 0.0;
  for (int round = 0; round < def.max_rounds; ++round) {
    if (round == 0)
      packer.anneal(def.anneal_steps, def.anneal_temperature, def.anneal_scale_start,
                    def.anneal_scale_end, dt_md, rng, true);
    else
      packer.anneal(def.extra_steps, def.anneal_temperature, def.anneal_scale_end,
                    def.anneal_scale_end, dt_md, rng, false);
    const std::vector<double> xs = packer.x, ys = packer.y, vxs = packer.vx, vys = packer.vy;
    const double ss = packer.s;
    jammed = packer.jam(100.0 * def.jam_overlap, 200000);
    jammed = packer.jam(def.jam_overlap, 200000);
    feasible = packer.feasible_scale();
    out.rounds = round + 1;
    if (feasible >= 1.0 + fit_margin) break;
    if (round + 1 == def.max_rounds)
      throw std::runtime_error("random packing: does not fit without overlaps after " +
                               std::to_string(def.max_rounds) + " annealing rounds (jamming scale " +
                               std::to_string(jammed) + ", solid fraction too high for the box?)");
    packer.x = xs;
    packer.y = ys;
    packer.vx = vxs;
    packer.vy = vys;
    packer.s = ss;
  }

  // 5b. A packing that jams well above its true size (fewer grains than the box holds) would
  // be loose everywhere at it: compact it sideways at its true size instead (the right side a
  // piston), which closes the contacts, and centre it, leaving equal free strips at the sides.
  double span = w;
  if (def.compact_sideways && jammed > 1.0 + def.compact_above) {
    const std::vector<double> xs = packer.x, ys = packer.y;
    constexpr double inflation = 1e-4;  // the overlaps the piston leaves are well below it
    packer.s = 1.0 + inflation;
    const double side = packer.compact_sideways(def.jam_overlap, 200000);
    packer.s = 1.0;
    if (side <= w && packer.feasible_scale() >= 1.0 + fit_margin) {
      span = side;
      for (double& xi : packer.x) xi += 0.5 * (w - side);
    } else {
      packer.x = xs;
      packer.y = ys;
    }
    packer.right = w;
  }

  // Back to metres, in the order of the draw, at the true radii.
  out.width = def.width;
  out.height = def.height;
  out.jamming_scale = jammed;
  out.span = span * unit;
  out.centres.resize(n);
  out.radii.resize(n);
  for (std::size_t q = 0; q < n; ++q) {
    const std::size_t i = order[q];
    out.radii[i] = def.radii[cls[i]];
    out.centres[i] = {packer.x[q] * unit, packer.y[q] * unit};
  }
  // 6. A layer on each plate.
  settle_on_plates(out, std::max(0.01, 2.0 * (jammed - 1.0)));
  measure_random_packing(out, def.near_gap, def.touch_tolerance);
  return out;
}

std::size_t add_random_packing(Simulation& sim, const RandomPacking& packing,
                               const RandomPackingDef& def) {
  sim.grains.reserve(sim.grains.size() + packing.radii.size());
  for (std::size_t i = 0; i < packing.radii.size(); ++i)
    sim.grains.add(packing.centres[i], packing.radii[i],
                   mass_properties(def.mass_model, def.rho, packing.radii[i], def.thickness));
  return packing.radii.size();
}

RandomPacking add_random_packing(Simulation& sim, const RandomPackingDef& def) {
  RandomPacking packing = make_random_packing(def);
  add_random_packing(sim, packing, def);
  return packing;
}

}  // namespace rolldem
