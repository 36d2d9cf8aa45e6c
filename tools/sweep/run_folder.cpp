#include "run_folder.h"

namespace rolldem {

std::string run_folder_name(const SweepPoint& point) {
  std::string name;
  for (const auto& [key, value] : point) name += (name.empty() ? "" : ",") + key + "=" + value;
  return name;
}

std::optional<SweepPoint> parse_run_folder_name(const std::string& name) {
  SweepPoint point;
  std::size_t begin = 0;
  while (begin <= name.size()) {
    std::size_t end = name.find(',', begin);
    if (end == std::string::npos) end = name.size();
    const std::string pair = name.substr(begin, end - begin);
    const std::size_t equals = pair.find('=');
    if (equals == std::string::npos || equals == 0 || equals + 1 == pair.size()) return std::nullopt;
    point.emplace_back(pair.substr(0, equals), pair.substr(equals + 1));
    begin = end + 1;
  }
  return point;
}

}  // namespace rolldem
