// rolldem-pair: the two-body laboratory (contract in README.md and issue 2).
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>

#include "atomic_file.h"
#include "pair_cli.h"

using namespace rolldem;

int main(int argc, char** argv) {
  PairCommand command;
  if (const ParseOutcome parsed = parse_pair_command(argc, argv, command); !parsed.go_on())
    return report(parsed);
  PairLab lab(command.lab);
  if (const ParseOutcome setup = check_pair_setup(command, lab); !setup.go_on())
    return report(setup);
  const StabilityEstimate& s = lab.stability();
  if (command.stability) {
    std::fprintf(stderr,
                 "dt_critical %.6g s (limited by %s); springs only %.6g s; dashpots only %.6g s; "
                 "paper eq. 38 %.6g s; default dt %.6g s\n",
                 s.dt_critical, s.limited_by.c_str(), s.dt_springs_only, s.dt_dashpots_only,
                 s.dt_paper_eq38, lab.default_dt());
    return 0;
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
  // Standard output is checked like a file: a full disk or a closed pipe is an error, exit 4.
  try {
    if (command.out.empty()) {
      std::cout << csv.str() << std::flush;
      if (!std::cout) throw std::runtime_error("cannot write standard output");
    } else {
      write_file_atomically(command.out, csv.str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rolldem-pair: error: %s\n", e.what());
    return 4;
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
