// rolldem-study stability: the stability map (docs/speed-accuracy-stability.md). For sticking
// hexagonal lattices over k_s/k_n, k_r, k_theta, c_theta and the inertia model, and for the
// S.G. panel (case C) and the landslide slope at their set-up state (the slope also settled)
// with the dashpots on and off, the measured largest stable dt (stable_dt_search.h) beside rolldem's estimate and the
// paper's eq. 38. One row of stability.csv per point, rewritten whole after each point.
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "atomic_file.h"
#include "checkpoint.h"
#include "contact_flags.h"
#include "panel.h"
#include "plot_script.h"
#include "settle.h"
#include "slope.h"
#include "stable_dt_search.h"
#include "study_registry.h"

namespace rolldem {

namespace {

constexpr const char* kProgram = "rolldem-study stability";

struct StabilityOptions {
  std::filesystem::path out = "out/study-stability";
  bool quick = false;
  bool pictures = true;
  long long steps = 3000;           // per trial
  double energy_factor = 10.0;      // BlowUpCriterion::energy_factor, -
  double balance_factor = 1.0;      // BlowUpCriterion::balance_factor, -
  double tolerance = 0.01;          // relative width of the final bracket, -
  std::string only;                 // one configuration of the map ("": all)
};

// One point of the map: how to build it and what to write beside its measurement.
struct MapPoint {
  std::string configuration;        // lattice | panel-C | slope-landslide | slope-landslide-settled | lattice-euler | panel-C-euler
  std::string varied;               // the parameter this line of the map varies
  std::string mass_model;           // sphere | disk
  std::string dashpots;             // off | on | on-but-c_theta (scenes: DashpotVariant)
  ContactParams contact;
  SimulationFactory build;
  Integrator integrator = Integrator::leapfrog;
};

const char* mass_name(MassModel m) { return m == MassModel::sphere ? "sphere" : "disk"; }

ContactParams without_dashpots(ContactParams p) {
  p.c_n = p.c_s = p.c_r = p.c_theta = 0.0;
  return p;
}

// Table I's stiffnesses (k_n 2.5e8, k_s 1e8, k_r 1e6, k_theta 2.5; linear law: the lattice's
// overlaps are 1e-6 m, where the exponential factor is 1 + 1e-4), dashpots off.
ContactParams lattice_base() {
  ContactParams p = without_dashpots(ContactParams{});
  p.normal_law = NormalLaw::linear;
  return p;
}

MapPoint lattice_point(const std::string& varied, MassModel mass, const ContactParams& contact) {
  MapPoint m{"lattice", varied, mass_name(mass),
             contact.c_n > 0.0 || contact.c_theta > 0.0 ? "on" : "off", contact, {}};
  m.build = [mass, contact] {
    StickingLatticeDef def;
    def.mass_model = mass;
    def.contact = contact;
    return build_sticking_lattice(def);
  };
  return m;
}

// The lines of the lattice map, each varying one parameter from lattice_base().
std::vector<MapPoint> lattice_points(bool quick) {
  const std::vector<double> ks_ratios = quick ? std::vector<double>{0.1, 0.4, 1.0}
                                              : std::vector<double>{0.05, 0.1, 0.2, 0.3, 0.4, 0.6, 0.8, 1.0};
  const std::vector<double> k_rs = quick ? std::vector<double>{1e8}
                                         : std::vector<double>{0.0, 1e6, 1e7, 3e7, 1e8, 3e8};  // N/m
  const std::vector<double> k_thetas = quick ? std::vector<double>{2500.0}
                                             : std::vector<double>{0.0, 2.5, 250.0, 2500.0, 25000.0};  // N m/rad
  // Table I's c_n = c_s = c_r = 0.4 N s/m with the moment dashpot c_theta (N m s/rad) varied.
  const std::vector<double> c_thetas = quick ? std::vector<double>{1e-3}
                                             : std::vector<double>{0.0, 1e-4, 1e-3, 1e-2, 0.4};
  const std::vector<MassModel> masses =
      quick ? std::vector<MassModel>{MassModel::sphere} : std::vector<MassModel>{MassModel::sphere, MassModel::disk};
  std::vector<MapPoint> out;
  for (MassModel mass : {MassModel::sphere, MassModel::disk})
    for (double ratio : ks_ratios) {
      if (quick && mass == MassModel::disk && ratio != 0.4) continue;
      ContactParams p = lattice_base();
      p.k_s = ratio * p.k_n;
      out.push_back(lattice_point("k_s_over_k_n", mass, p));
    }
  for (MassModel mass : masses)
    for (double k_r : k_rs) {
      ContactParams p = lattice_base();
      p.k_r = k_r;
      out.push_back(lattice_point("k_r", mass, p));
    }
  for (MassModel mass : masses)
    for (double k_theta : k_thetas) {
      ContactParams p = lattice_base();
      p.k_theta = k_theta;
      out.push_back(lattice_point("k_theta", mass, p));
    }
  for (double c_theta : c_thetas) {
    ContactParams p = lattice_base();
    p.c_n = p.c_s = p.c_r = 0.4;
    p.c_theta = c_theta;
    out.push_back(lattice_point("c_theta", MassModel::sphere, p));
  }
  return out;
}

// The scenes' dashpot settings: the table's c_n, c_s, c_r (normal_on) and c_theta (moment_on).
struct DashpotVariant {
  const char* dashpots;
  bool normal_on, moment_on;
};
constexpr DashpotVariant kDashpotVariants[] = {
    {"off", false, false}, {"on-but-c_theta", true, false}, {"on", true, true}};

// Where the settled slope of a dashpot setting is kept between trials.
std::filesystem::path settled_checkpoint(const std::filesystem::path& folder, const std::string& dashpots) {
  return folder / ("settled-slope-dashpots-" + dashpots + ".bin");
}

// The landslide slope as its loading starts: settled under gravity as rolldem-slope settles it
// (scenes/settle.h, at 0.8 of the estimate's dt_uncapped, its default dt), the footing placed on
// the crest and moving. Settled on the first call, without the moment dashpot: left unclamped
// at that dt it chatters at its cap and holds the kinetic energy at 1e-3 of its peak, so the
// slope never settles (measured); each call restores the settled state from `checkpoint` and
// puts def's c_theta back. Throws std::runtime_error when the slope does not settle.
SimulationFactory settled_slope(const SlopeDef& def, const std::filesystem::path& checkpoint) {
  auto settled = std::make_shared<bool>(false);
  return [def, checkpoint, settled] {
    SlopeDef settling = def;
    settling.contact.c_theta = 0.0;
    auto sim = std::make_unique<Simulation>(0.1 * def.r);
    Slope slope = build_slope(*sim, settling);
    if (*settled) {
      CheckpointReader reader = CheckpointReader::open(checkpoint);
      read_simulation(reader, *sim);
      reader.finish();
    } else {
      sim->dt = 0.8 * setup_estimate(*sim).dt_uncapped;
      const SettleResult r = settle(*sim, SettleOptions{});
      if (!r.settled) throw std::runtime_error("the landslide slope did not settle: " + r.message);
      place_footing(*sim, slope, settling);
      CheckpointWriter w;
      write_simulation(w, *sim);
      write_file_atomically(checkpoint, w.file());
      *settled = true;
    }
    sim->grain_contact.c_theta = sim->wall_contact.c_theta = sim->plates.rolling.c = def.contact.c_theta;
    return sim;
  };
}

// The S.G. panel as built (skin 0.4 r).
SimulationFactory panel_factory(const PanelDef& panel) {
  return [panel] {
    auto sim = std::make_unique<Simulation>(0.4 * 0.005);
    build_panel(*sim, panel);
    return sim;
  };
}

// The scenes as built (the state a run's dt is chosen in), and the slope settled, with Table I
// / II's dashpots (c_theta as the table gives it, unclamped: --moment-dashpot paper), with all
// of them but c_theta, and with none.
std::vector<MapPoint> scene_points(bool quick, const std::filesystem::path& folder) {
  const std::vector<DashpotVariant> variants(std::begin(kDashpotVariants),
                                             std::begin(kDashpotVariants) + (quick ? 1 : 3));
  auto with = [](ContactParams p, const DashpotVariant& v) {
    if (!v.normal_on) p.c_n = p.c_s = p.c_r = 0.0;
    if (!v.moment_on) p.c_theta = 0.0;
    return p;
  };
  std::vector<MapPoint> out;
  for (const DashpotVariant& v : variants) {
    PanelDef panel;
    panel.contact = with(panel_contact(RollingCase::C), v);
    out.push_back({"panel-C", "dashpots", "sphere", v.dashpots, panel.contact, panel_factory(panel)});
  }
  for (const DashpotVariant& v : variants) {
    SlopeDef slope = slope_paper_def(SlopeMode::landslide);
    slope.contact = with(slope.contact, v);
    // As loading starts, but on the packing as built (not settled): gravity on, the footing
    // placed on the crest and moving down at 0.69 m/s.
    out.push_back({"slope-landslide", "dashpots", "sphere", v.dashpots, slope.contact, [slope] {
                     auto sim = std::make_unique<Simulation>(0.1 * slope.r);
                     Slope built = build_slope(*sim, slope);
                     place_footing(*sim, built, slope);
                     return sim;
                   }});
  }
  if (quick) return out;
  for (const DashpotVariant& v : variants) {
    SlopeDef slope = slope_paper_def(SlopeMode::landslide);
    slope.contact = with(slope.contact, v);
    out.push_back({"slope-landslide-settled", "dashpots", "sphere", v.dashpots, slope.contact,
                   settled_slope(slope, settled_checkpoint(folder, v.dashpots))});
  }
  return out;
}

// Forward Euler on the lattice (Table I's dashpots off and on) and on the panel: the method
// that fails. Its growth factor on an undamped mode is sqrt(1 + (h omega)^2) > 1 at any h, so
// its "limit" is where the growth over the trial's steps stays below the criterion: it falls
// with the length of the run, and only the dashpots give it a true one.
std::vector<MapPoint> euler_points(bool quick) {
  std::vector<MapPoint> out;
  ContactParams damped = lattice_base();
  damped.c_n = damped.c_s = damped.c_r = 0.4;  // Table I's, N s/m
  for (const ContactParams& p : {lattice_base(), damped}) {
    MapPoint m = lattice_point("integrator", MassModel::sphere, p);
    m.configuration = "lattice-euler";
    m.integrator = Integrator::euler;
    out.push_back(std::move(m));
  }
  if (quick) return out;
  PanelDef panel;
  panel.contact = panel_contact(RollingCase::C);
  panel.contact.c_theta = 0.0;  // the "on-but-c_theta" variant of the scene points
  out.push_back({"panel-C-euler", "integrator", "sphere", "on-but-c_theta", panel.contact,
                 panel_factory(panel), Integrator::euler});
  return out;
}

std::string csv_header() {
  return "configuration,varied,k_n,k_s_over_k_n,k_r,k_theta,c_n,c_theta,mass_model,dashpots,grains,"
         "dt_measured,dt_unstable,estimate_dt_critical,estimate_dt_uncapped,estimate_dt_springs,"
         "eq38_dt,measured_over_critical,measured_over_uncapped,eq38_over_measured,limited_by,"
         "energy_ratio_at_limit,balance_ratio_at_limit,bracketed,trials,steps,wall_seconds,integrator\n";
}

std::string csv_row(const MapPoint& m, std::size_t grains, const StabilityEstimate& e,
                    const StableDtSearch& s) {
  const ContactParams& p = m.contact;
  char b[1024];
  std::snprintf(b, sizeof b,
                "%s,%s,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%s,%s,%zu,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,"
                "%.5f,%.5f,%.5f,%s,%.4g,%.4g,%d,%d,%lld,%.2f,%s\n",
                m.configuration.c_str(), m.varied.c_str(), p.k_n, p.k_s / p.k_n, p.k_r, p.k_theta,
                p.c_n, p.c_theta, m.mass_model.c_str(), m.dashpots.c_str(), grains, s.dt_stable,
                s.dt_unstable, e.dt_critical, e.dt_uncapped, e.dt_springs_only, e.dt_paper_eq38,
                s.dt_stable / e.dt_critical, s.dt_stable / e.dt_uncapped,
                e.dt_paper_eq38 / s.dt_stable, e.limited_by.c_str(), s.at_stable.energy_ratio, s.at_stable.balance_ratio,
                s.bracketed ? 1 : 0, s.trials, s.steps, s.wall_seconds, integrator_name(m.integrator));
  return b;
}

int run_stability(const StabilityOptions& o) {
  if (const std::string why = unwritable_folder(o.out, true); !why.empty()) {
    std::fprintf(stderr, "%s: error: --out: %s\n", kProgram, why.c_str());
    return 4;
  }
  std::vector<MapPoint> points = lattice_points(o.quick);
  for (MapPoint& m : scene_points(o.quick, o.out)) points.push_back(std::move(m));
  for (MapPoint& m : euler_points(o.quick)) points.push_back(std::move(m));
  if (!o.only.empty())
    std::erase_if(points, [&](const MapPoint& m) { return m.configuration != o.only; });
  BlowUpCriterion criterion;
  criterion.steps = o.steps;
  criterion.energy_factor = o.energy_factor;
  criterion.balance_factor = o.balance_factor;
  const std::filesystem::path csv_path = o.out / "stability.csv";
  std::string csv = csv_header();
  for (const MapPoint& m : points) {
    std::unique_ptr<Simulation> probe;
    try {
      probe = m.build();
    } catch (const std::runtime_error& ex) {
      std::fprintf(stderr, "%s: error: %s: %s\n", kProgram, m.configuration.c_str(), ex.what());
      return 3;
    }
    const StabilityEstimate e = setup_estimate(*probe);
    // In the scenes the capped dashpots saturate rather than blow up (src/stability.h), so
    // where they set dt_critical the search starts from the limit without them.
    const double guess = m.configuration == "lattice" ? e.dt_critical : e.dt_uncapped;
    const Integrator integrator = m.integrator;
    const SimulationConfigure configure = [integrator](Simulation& sim) { sim.integrator = integrator; };
    const StableDtSearch s = measure_stable_dt(m.build, configure, criterion, guess, o.tolerance);
    csv += csv_row(m, probe->grains.size(), e, s);
    try {
      write_file_atomically(csv_path, csv);
    } catch (const std::exception& ex) {
      std::fprintf(stderr, "%s: error: %s\n", kProgram, ex.what());
      return 4;
    }
    std::fprintf(stderr,
                 "%s: %s %s (%s, dashpots %s, k_s/k_n %.3g, k_r %.3g, k_theta %.3g, c_theta %.3g): "
                 "measured %.4g s, estimate %.4g s (uncapped %.4g), eq. 38 %.4g s; %d trials, %.1f s\n",
                 kProgram, m.configuration.c_str(), m.varied.c_str(), m.mass_model.c_str(),
                 m.dashpots.c_str(), m.contact.k_s / m.contact.k_n, m.contact.k_r, m.contact.k_theta,
                 m.contact.c_theta, s.dt_stable, e.dt_critical, e.dt_uncapped, e.dt_paper_eq38,
                 s.trials, s.wall_seconds);
  }
  for (const DashpotVariant& v : kDashpotVariants) {
    std::error_code ignored;  // a settled slope's checkpoint served its trials
    std::filesystem::remove(settled_checkpoint(o.out, v.dashpots), ignored);
  }
  std::fprintf(stderr, "%s: %zu points in %s\n", kProgram, points.size(), csv_path.c_str());
  if (o.pictures) run_plot_script("plot_study_stability.py", {o.out.string()}, kProgram);
  return 0;
}

int stability_main(int argc, char** argv) {
  CLI::App app{"rolldem-study stability: the measured largest stable dt (bisection on blow-up) of "
               "sticking lattices and of the panel and slope, beside rolldem's estimate and eq. 38",
               kProgram};
  StabilityOptions o;
  app.add_option("--out", o.out, "folder for stability.csv and stability-map.png")->capture_default_str();
  app.add_flag("--quick", o.quick, "a reduced map (about a minute)");
  bool no_pictures = false;
  app.add_flag("--no-pictures", no_pictures, "skip stability-map.png");
  app.add_option("--steps", o.steps, "steps per trial")
      ->check(CLI::Range(100LL, 1000000LL))->capture_default_str();
  app.add_option("--energy-factor", o.energy_factor,
                 "blow-up: kinetic + stored energy above this times the energy put in, -")
      ->check(finite_in_range(2.0, 1e12))->capture_default_str();
  app.add_option("--balance-factor", o.balance_factor,
                 "blow-up: energy created (drift of the ledger's balance) above this times the energy put in, -")
      ->check(finite_in_range(1e-3, 1e12))->capture_default_str();
  app.add_option("--tolerance", o.tolerance, "relative width of the final bisection bracket, -")
      ->check(finite_in_range(1e-4, 0.5))->capture_default_str();
  app.add_option("--only", o.only, "run one configuration of the map (the full map's points; --quick's without the settled slope)")
      ->check(CLI::IsMember({"lattice", "panel-C", "slope-landslide", "slope-landslide-settled", "lattice-euler", "panel-C-euler"}));
  if (const int code = parse_or_exit_code(app, argc, argv); code >= 0) return code;
  o.pictures = !no_pictures;
  return run_stability(o);
}

const StudyCommandRegistration registration{
    {"stability", "measured stable dt of sticking lattices and scenes vs the estimate and eq. 38",
     stability_main}};

}  // namespace

}  // namespace rolldem
