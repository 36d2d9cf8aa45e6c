// rolldem-study: speed against accuracy (docs/speed-accuracy.md). One subcommand per part of
// the study; each writes one CSV row per run and its charts as PNG into --out.
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "study_registry.h"

namespace {

void print_usage(std::FILE* to) {
  std::fprintf(to, "rolldem-study: speed against accuracy of rolldem's methods and knobs "
                   "(docs/speed-accuracy.md).\nUsage: rolldem-study COMMAND [OPTIONS]  "
                   "(rolldem-study COMMAND --help for its options)\n\nCommands:\n");
  for (const auto& c : rolldem::study_commands())
    std::fprintf(to, "  %-12s %s\n", c.name.c_str(), c.summary.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    print_usage(argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  for (const auto& c : rolldem::study_commands()) {
    if (c.name != argv[1]) continue;
    std::string program = std::string("rolldem-study ") + argv[1];
    std::vector<char*> args{program.data()};
    for (int i = 2; i < argc; ++i) args.push_back(argv[i]);
    return c.run(static_cast<int>(args.size()), args.data());
  }
  std::string names;
  for (const auto& c : rolldem::study_commands()) names += (names.empty() ? "" : ", ") + c.name;
  std::fprintf(stderr, "rolldem-study: error: unknown command '%s' (one of: %s)\n", argv[1], names.c_str());
  return 2;
}
