// rolldem-pair: the two-body laboratory (contract in README.md and issue 2).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>
#include <string>

#include "atomic_file.h"
#include "contact_flags.h"
#include "pair_lab.h"

using namespace rolldem;

int main(int argc, char** argv) {
  CLI::App app{"rolldem-pair: two bodies in contact under the Li-Chu-Feng (2005) law; "
               "writes one CSV row every N steps. SI units throughout.",
               "rolldem-pair"};
  PairLabConfig c;
  std::string body_b = "disk";
  app.add_option("--body-b", body_b,
                 "body B: disk (a grain), or wall (the fixed line y = y_b, normal +y, A above)")
      ->check(CLI::IsMember({"disk", "wall"}))
      ->capture_default_str();
  auto add = [&](const char* flag, double& field, const char* help, CLI::Validator v) {
    app.add_option(flag, field, help)->check(v)->capture_default_str();
  };
  add("--r-a", c.r_a, "radius of A, m", finite_positive());
  add("--r-b", c.r_b, "radius of B, m", finite_positive());
  add("--rho", c.rho, "density, kg/m^3", finite_positive());
  add_mass_model_flag(app, c.mass_model);
  add("--thickness", c.thickness, "thickness for --mass-model disk, m", finite_positive());
  add("--x-a", c.position_a.x, "centre of A, x, m", finite_number());
  add("--y-a", c.position_a.y, "centre of A, y, m", finite_number());
  add("--x-b", c.position_b.x, "centre of B, x, m (unused for a wall)", finite_number());
  add("--y-b", c.position_b.y, "centre of B, y, m (for a wall: the line y = y_b)", finite_number());
  add("--vx-a", c.velocity_a.x, "velocity of A, x, m/s", finite_number());
  add("--vy-a", c.velocity_a.y, "velocity of A, y, m/s", finite_number());
  add("--omega-a", c.omega_a, "angular velocity of A, rad/s (counter-clockwise)", finite_number());
  add("--vx-b", c.velocity_b.x, "velocity of B, x, m/s", finite_number());
  add("--vy-b", c.velocity_b.y, "velocity of B, y, m/s", finite_number());
  add("--omega-b", c.omega_b, "angular velocity of B, rad/s", finite_number());
  app.add_flag("--fixed-b", c.fixed_b, "B keeps its initial velocity whatever acts on it");
  add("--gravity-x", c.gravity.x, "body-force acceleration, x, m/s^2", finite_number());
  add("--gravity-y", c.gravity.y, "body-force acceleration, y, m/s^2", finite_number());
  add("--force-a-x", c.force_a.x, "constant force applied to A, x, N", finite_number());
  add("--force-a-y", c.force_a.y, "constant force applied to A, y, N", finite_number());
  add("--moment-a", c.moment_a, "constant moment applied to A, N m", finite_number());
  add_contact_flags(app, c.contact);
  add("--dt", c.dt, "time step, s (default: from --dt-rule)", finite_positive());
  std::string dt_rule = "auto";
  app.add_option("--dt-rule", dt_rule,
                 "time step when --dt is not given: auto (rolldem's stability estimate, with a "
                 "factor 2 margin and 50 steps a contact) or paper (eq. 38: 0.75 min sqrt(m/k_n))")
      ->check(CLI::IsMember({"auto", "paper"}))
      ->capture_default_str();
  add("--t-end", c.t_end, "simulated time, s", finite_non_negative());
  app.add_option("--every", c.every, "write a row every N steps")
      ->check(CLI::Range(1, 1 << 30))
      ->capture_default_str();
  std::string out;
  app.add_option("--out", out, "CSV file to write (default: standard output)");
  bool allow_unstable = false;
  app.add_flag("--allow-unstable", allow_unstable,
               "accept a --dt above the estimated stability limit");
  bool report = false;
  app.add_flag("--stability", report, "print the stability estimate to stderr and exit")->configurable(false);
  ConfigFile config(app);
  if (const int code = parse_or_exit_code(app, argc, argv); code >= 0) return code;
  c.wall = body_b == "wall";

  if (!c.wall && std::hypot(c.position_a.x - c.position_b.x, c.position_a.y - c.position_b.y) == 0.0) {
    std::cerr << "rolldem-pair: error: --x-a/--y-a and --x-b/--y-b: the centres coincide "
                 "(allowed: distinct centres)\n";
    return 2;
  }
  if (dt_rule == "paper" && c.dt == 0.0) {
    const MassProperties a = mass_properties(c.mass_model, c.rho, c.r_a, c.thickness);
    const MassProperties b = mass_properties(c.mass_model, c.rho, c.r_b, c.thickness);
    c.dt = 0.75 * std::sqrt(std::min(a.m, c.wall ? a.m : b.m) / c.contact.k_n);
  }
  PairLab lab(c);
  config.resolve("--dt", lab.dt());
  if (const int code = config.print_exit_code(); code >= 0) return code;
  const StabilityEstimate& s = lab.stability();
  if (report) {
    std::fprintf(stderr,
                 "dt_critical %.6g s (limited by %s); springs only %.6g s; dashpots only %.6g s; "
                 "paper eq. 38 %.6g s; default dt %.6g s\n",
                 s.dt_critical, s.limited_by.c_str(), s.dt_springs_only, s.dt_dashpots_only,
                 s.dt_paper_eq38, lab.default_dt());
    return 0;
  }
  if (c.dt > s.dt_critical && !allow_unstable) {
    std::fprintf(stderr,
                 "rolldem-pair: error: --dt %.6g s is above the stable limit %.6g s (limited by "
                 "%s; allowed: --dt <= %.6g, or pass --allow-unstable)\n",
                 c.dt, s.dt_critical, s.limited_by.c_str(), s.dt_critical);
    return 2;
  }

  std::ostringstream csv;
  csv << kPairCsvHeader << "\n";
  bool finite = true;
  double blow_up_time = 0.0;
  lab.run([&](const PairLabRow& row) {
    if (!finite) return;
    const std::string line = pair_csv_line(row);
    if (line.find("nan") != std::string::npos || line.find("inf") != std::string::npos) {
      finite = false;
      blow_up_time = row.t;
      return;
    }
    csv << line << "\n";
  });
  try {
    if (out.empty()) std::cout << csv.str();
    else write_file_atomically(out, csv.str());
  } catch (const std::exception& e) {
    std::cerr << "rolldem-pair: error: --out: " << e.what() << "\n";
    return 2;
  }
  if (!finite) {
    std::fprintf(stderr,
                 "rolldem-pair: unstable: non-finite state at t = %.6g s with dt = %.6g s; the "
                 "stability estimate recommends dt <= %.6g s (rows before it were written)\n",
                 blow_up_time, lab.dt(), s.dt_critical);
    return 3;
  }
  return 0;
}
