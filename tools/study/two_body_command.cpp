// rolldem-study two-body: error against dt of each integrator on the two-body closed forms, and
// Box2D's solver on the cases it can represent (tools/study/two_body.h, two_body_box2d.h).
// Writes DIR/two_body.csv (one row per measured value), DIR/orders.csv (the observed order of
// convergence per case and engine) and DIR/two_body.png (tools/plot_study_two_body.py).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "atomic_file.h"
#include "contact_flags.h"
#include "plot_script.h"
#include "study_registry.h"
#include "two_body.h"
#include "two_body_box2d.h"

namespace rolldem {
namespace {

constexpr const char* kProgram = "rolldem-study two-body";

// dt as fractions of each case's estimated stable limit: 0.8 (the scenes' default --dt-safety)
// halved down to 1/128 of it; --quick keeps every other one but the last.
const std::vector<double> kFractions = {0.8, 0.4, 0.2, 0.1, 0.05, 0.025, 0.0125, 0.00625};
const std::vector<double> kQuickFractions = {0.8, 0.2, 0.05};
// Where inside a step the impacts begin (two_body.h's gap_phase); the orders use the largest
// error over them.
const std::vector<double> kPhases = {0.0, 0.25, 0.5, 0.75};
const std::vector<double> kQuickPhases = {0.0, 0.5};
const std::vector<double> kNoPhase = {0.0};
// Box2D at the usual 60 Hz and at DEM-like steps, s.
const std::vector<double> kBox2dSteps = {1.0 / 60.0, 1e-3, 1e-4, 1e-5};
const std::vector<double> kQuickBox2dSteps = {1.0 / 60.0, 1e-4};

int run(int argc, char** argv) {
  CLI::App app{"rolldem-study two-body: the two-body closed forms (restitution, contact time, "
               "oblique-impact spin, rolling stop distance) against dt for each integrator, and "
               "Box2D's own solver on the cases it can represent. Exit codes: 0 done, 2 bad input, "
               "3 leapfrog or velocity Verlet went unstable below the limit, 4 output failed.",
               kProgram};
  bool quick = false, no_pictures = false;
  std::string out = "out/study-two-body";
  app.add_flag("--quick", quick,
               "a reduced matrix (3 dt and 2 gap phases per integrator, 2 dt for Box2D): seconds");
  app.add_option("--out", out, "output folder")->capture_default_str();
  app.add_flag("--no-pictures", no_pictures, "skip the PNG chart");
  if (const ParseOutcome parsed = parse_command_line(app, argc, argv); !parsed.go_on())
    return report(parsed);
  if (const std::string problem = unwritable_folder(out, true); !problem.empty())
    return report(input_error(kProgram, "--out: " + problem));

  std::vector<TwoBodyRow> rows;
  bool unexpected_blow_up = false;
  for (TwoBodyFamily family : kTwoBodyFamilies)
    for (Integrator integrator : {Integrator::leapfrog, Integrator::velocity_verlet, Integrator::euler})
      for (double fraction : quick ? kQuickFractions : kFractions)
        for (double phase : has_gap_phase(family) ? (quick ? kQuickPhases : kPhases) : kNoPhase)
          for (TwoBodyRow& r : run_two_body(family, integrator, fraction, phase)) {
            if (integrator != Integrator::euler && r.note.rfind("unstable", 0) == 0) unexpected_blow_up = true;
            rows.push_back(std::move(r));
          }
  for (double dt : quick ? kQuickBox2dSteps : kBox2dSteps)
    for (TwoBodyRow& r : run_box2d_two_body(dt)) rows.push_back(std::move(r));

  std::string csv = std::string(kTwoBodyCsvHeader) + "\n";
  for (const TwoBodyRow& r : rows) csv += two_body_csv_line(r) + "\n";
  std::string orders = "case,engine,order,points,error_at_largest_dt\n";  // envelope over phases
  std::printf("%-22s %-22s %8s %6s %14s\n", "case", "engine", "order", "points", "err(largest dt)");
  for (const ConvergenceOrder& c : convergence_orders(rows)) {
    char line[256];
    std::snprintf(line, sizeof line, "%s,%s,%.4g,%d,%.4g\n", c.case_name.c_str(), c.engine.c_str(),
                  c.order, c.points, c.error_at_largest_dt);
    orders += line;
    std::printf("%-22s %-22s %8.3f %6d %14.3e\n", c.case_name.c_str(), c.engine.c_str(), c.order,
                c.points, c.error_at_largest_dt);
  }
  const std::filesystem::path dir(out);
  try {
    write_file_atomically(dir / "two_body.csv", csv);
    write_file_atomically(dir / "orders.csv", orders);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", kProgram, e.what());
    return 4;
  }
  std::printf("wrote %s and %s\n", (dir / "two_body.csv").c_str(), (dir / "orders.csv").c_str());
  if (!no_pictures) run_plot_script("plot_study_two_body.py", {dir.string()}, kProgram);
  if (unexpected_blow_up) {
    std::fprintf(stderr, "%s: error: leapfrog or velocity Verlet went unstable below the estimated "
                         "limit (see the note column)\n", kProgram);
    return 3;
  }
  return 0;
}

const StudyCommandRegistration kRegistration{
    {"two-body", "error against dt of each integrator on the two-body closed forms, and Box2D's solver",
     run}};

}  // namespace
}  // namespace rolldem
