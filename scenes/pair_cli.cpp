#include "pair_cli.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "atomic_file.h"
#include "config_file.h"
#include "scene_flags.h"

namespace rolldem {

namespace {

constexpr const char* kProgram = "rolldem-pair";
// The output is held in memory until written whole: at most this many rows (~300 bytes each).
constexpr double kMaxRows = 1e6;
constexpr double kMaxSteps = 1e10;

}  // namespace

ParseOutcome parse_pair_command(int argc, const char* const* argv, PairCommand& command) {
  CLI::App app{"rolldem-pair: two bodies in contact under the Li-Chu-Feng (2005) law; "
               "writes one CSV row every N steps. SI units throughout. Exit codes: 0 done, "
               "2 bad input, 3 unstable (rows before it written), 4 the output could not be written.",
               kProgram};
  PairLabConfig& c = command.lab;
  std::string body_b = "disk";
  app.add_option("--body-b", body_b,
                 "body B: disk (a grain), or wall (the fixed line y = y_b, normal +y, A above)")
      ->check(CLI::IsMember({"disk", "wall"}))
      ->capture_default_str();
  auto add = [&](const char* flag, double& field, const char* help, CLI::Validator v) {
    app.add_option(flag, field, help)->check(v)->capture_default_str();
  };
  // Radii from a micron to 10 m, and centres within a km of the origin, keep the broad phase's
  // float boxes (scaled by 1 / r) far inside float range.
  const CLI::Validator radius = finite_in_range(1e-6, 10.0), coordinate = finite_in_range(-1e3, 1e3);
  add("--r-a", c.r_a, "radius of A, m", radius);
  add("--r-b", c.r_b, "radius of B, m", radius);
  add("--rho", c.rho, "density, kg/m^3", finite_in_range(1e-3, 1e5));
  add_mass_model_flag(app, c.mass_model);
  add("--thickness", c.thickness, "thickness for --mass-model disk, m", finite_in_range(1e-6, 10.0));
  add("--x-a", c.position_a.x, "centre of A, x, m", coordinate);
  add("--y-a", c.position_a.y, "centre of A, y, m", coordinate);
  add("--x-b", c.position_b.x, "centre of B, x, m (unused for a wall)", coordinate);
  add("--y-b", c.position_b.y, "centre of B, y, m (for a wall: the line y = y_b)", coordinate);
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
  add_integrator_flag(app, c.integrator);
  add("--dt", c.dt, "time step, s (default: from --dt-rule)", finite_positive());
  app.add_option("--dt-rule", command.dt_rule,
                 "time step when --dt is not given: auto (rolldem's stability estimate, with a "
                 "factor 2 margin and 50 steps a contact) or paper (eq. 38: 0.75 min sqrt(m/k_n))")
      ->check(CLI::IsMember({"auto", "paper"}))
      ->capture_default_str();
  add("--t-end", c.t_end, "simulated time, s", finite_non_negative());
  app.add_option("--every", c.every, "write a row every N steps")
      ->check(CLI::Range(1, 1 << 30))
      ->capture_default_str();
  app.add_option("--out", command.out, "CSV file to write (default: standard output)");
  app.add_flag("--allow-unstable", command.allow_unstable,
               "accept a --dt above the estimated stability limit");
  app.add_flag("--stability", command.stability, "print the stability estimate to stderr and exit")
      ->configurable(false);
  ConfigFile config(app);
  if (ParseOutcome parsed = parse_command_line(app, argc, argv); !parsed.go_on()) return parsed;
  c.wall = body_b == "wall";

  if (!c.wall && std::hypot(c.position_a.x - c.position_b.x, c.position_a.y - c.position_b.y) == 0.0)
    return input_error(kProgram, "--x-a/--y-a and --x-b/--y-b: the centres coincide (allowed: distinct centres)");
  if (command.dt_rule == "paper" && c.dt == 0.0) {
    const MassProperties a = mass_properties(c.mass_model, c.rho, c.r_a, c.thickness);
    const MassProperties b = mass_properties(c.mass_model, c.rho, c.r_b, c.thickness);
    c.dt = 0.75 * std::sqrt(std::min(a.m, c.wall ? a.m : b.m) / c.contact.k_n);
    if (!std::isfinite(c.dt))
      return input_error(kProgram, "--dt-rule paper: eq. 38 needs --k-n > 0 (allowed: give --dt)");
  }
  if (config.printing()) {
    config.resolve("--dt", PairLab(c).dt());
    return {0, config.effective()};
  }
  return {};
}

ParseOutcome check_pair_setup(const PairCommand& command, const PairLab& lab) {
  const StabilityEstimate& s = lab.stability();
  char b[300];
  if (!command.stability && !(lab.dt() > 0.0 && std::isfinite(lab.dt())))
    return input_error(kProgram, "--dt: no finite time step follows from the contact law (no "
                                 "stiffness or dashpot; allowed: give --dt)");
  if (!command.stability && command.lab.dt > s.dt_critical && !command.allow_unstable) {
    std::snprintf(b, sizeof b,
                  "--dt: %.6g s is above the stable limit %.6g s (limited by %s; allowed: --dt "
                  "<= %.6g, or pass --allow-unstable)",
                  command.lab.dt, s.dt_critical, s.limited_by.c_str(), s.dt_critical);
    return input_error(kProgram, b);
  }
  const double steps = command.lab.t_end / lab.dt();
  if (!command.stability && (steps > kMaxSteps || steps / command.lab.every > kMaxRows)) {
    std::snprintf(b, sizeof b,
                  "--t-end: %.6g s is %.3g steps of %.3g s and %.3g rows (allowed: at most "
                  "%.0e steps and %.0e rows; raise --every or --dt)",
                  command.lab.t_end, steps, lab.dt(), steps / command.lab.every, kMaxSteps, kMaxRows);
    return input_error(kProgram, b);
  }
  if (!command.out.empty() && std::filesystem::exists(command.out) &&
      !std::filesystem::is_regular_file(command.out))
    return input_error(kProgram, "--out: " + command.out +
                                     " is not a regular file (allowed: a new or regular file)");
  if (!command.out.empty())
    if (const std::string problem =
            unwritable_folder(std::filesystem::path(command.out).parent_path(), false);
        !problem.empty())
      return input_error(kProgram, "--out: " + problem);
  return {};
}

}  // namespace rolldem
