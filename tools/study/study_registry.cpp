#include "study_registry.h"

#include <algorithm>

namespace rolldem {

std::vector<StudyCommand>& study_commands() {
  static std::vector<StudyCommand> commands;
  return commands;
}

StudyCommandRegistration::StudyCommandRegistration(StudyCommand command) {
  auto& all = study_commands();
  all.push_back(std::move(command));
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
}

}  // namespace rolldem
