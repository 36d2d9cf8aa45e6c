// rolldem-panel: the panel in uniaxial compression (section 6.1 of the paper).
#include <cstdio>

#include "panel_cli.h"

using namespace rolldem;

int main(int argc, char** argv) {
  PanelCommand command;
  if (const ParseOutcome parsed = parse_panel_command(argc, argv, command); !parsed.go_on())
    return report(parsed);
  // Broad-phase skin 0.4 r_min by default (--skin): up to 0.5 r the lattice's second neighbours stay out of the
  // candidate list, and a grain thrown out at 10-20 m/s crosses it 4x less often than at 0.1 r
  // (the default S.G. run: 86.6 -> 55.6 s on 2 threads, load.csv identical byte for byte).
  Simulation sim(command.flags.skin_length(command.def.grains == PanelGrains::large ? 0.010 : 0.00435, 0.4));
  const Panel panel = build_panel(sim, command.def);
  if (const ParseOutcome setup = check_panel_setup(command, panel); !setup.go_on())
    return report(setup);
  sim.threads = command.flags.thread_count();
  const PanelDef& def = command.def;
  const SceneProbe probe{[&] { return def.rate * sim.time(); },
                         [&] { return panel_load(sim, panel); },
                         {}};
  std::fprintf(stderr, "rolldem-panel: %zu grains, %.1f x %.1f cm, %zu + %zu on the plates, %d thread%s\n",
               sim.grains.size(), 100 * panel.width, 100 * panel.height, panel.top.size(),
               panel.bottom.size(), sim.threads, sim.threads == 1 ? "" : "s");
  const SceneRunResult r = run_scene(sim, probe, command.run, "rolldem-panel");
  if (r.exit_code != 0) {
    const char* kind = r.exit_code == 3 ? "unstable" : r.exit_code > 128 ? "stopped" : "error";
    std::fprintf(stderr, "rolldem-panel: %s: %s\n", kind, r.message.c_str());
    return r.exit_code;
  }
  std::fprintf(stderr, "rolldem-panel: %lld steps of %.4g s in %.1f s (%.3g particle-steps/s); peak load %.4g N at %.3g mm; wrote %s\n",
               r.steps, r.dt, r.wall_seconds, double(r.steps_run) * sim.grains.size() / r.wall_seconds,
               r.peak_load, 1e3 * r.peak_displacement, command.run.out.c_str());
  return 0;
}
