#include "sweep_axes.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "config_file.h"

namespace rolldem {

namespace {

bool made_of(const std::string& text, const std::string& extra, bool upper) {
  return !text.empty() && std::all_of(text.begin(), text.end(), [&](char c) {
           return (c >= 'a' && c <= 'z') || (upper && c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                  extra.find(c) != std::string::npos;
         });
}

double parse_number(const std::string& text, const std::string& where) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v))
    throw std::invalid_argument(where + ": '" + text + "' is not a finite number (allowed: start:stop:count)");
  return v;
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::size_t begin = 0;
  for (std::size_t end; (end = text.find(separator, begin)) != std::string::npos; begin = end + 1)
    parts.push_back(text.substr(begin, end - begin));
  parts.push_back(text.substr(begin));
  return parts;
}

// start:stop:count, evenly spaced, both ends included; rounded to 12 significant digits and
// written shortest, so that 0.3:0.7:5 gives 0.4 (not 0.40000000000000002) and 1e6:3e6:3 2e+06.
std::vector<std::string> range_values(const std::string& text, const std::string& where) {
  const std::vector<std::string> parts = split(text, ':');
  if (parts.size() != 3) throw std::invalid_argument(where + ": '" + text + "' is not a range (allowed: start:stop:count)");
  const double start = parse_number(parts[0], where), stop = parse_number(parts[1], where);
  char* end = nullptr;
  const long count = std::strtol(parts[2].c_str(), &end, 10);
  if (parts[2].empty() || *end != '\0' || count < 2 || count > 100000)
    throw std::invalid_argument(where + ": count '" + parts[2] + "' (allowed: an integer from 2 to 100000)");
  std::vector<std::string> values;
  for (long i = 0; i < count; ++i) {
    const double v = start + (stop - start) * static_cast<double>(i) / static_cast<double>(count - 1);
    char b[32];
    std::snprintf(b, sizeof b, "%.12g", v);
    values.push_back(exact_number(std::strtod(b, nullptr)));
  }
  return values;
}

}  // namespace

SweepAxis parse_axis(const std::string& text) {
  const std::string where = "--set " + text;
  const std::size_t equals = text.find('=');
  if (equals == std::string::npos) throw std::invalid_argument(where + ": no '=' (allowed: KEY=V1,V2,... or KEY=start:stop:count)");
  SweepAxis axis;
  axis.key = text.substr(0, equals);
  if (!made_of(axis.key, "_", false))
    throw std::invalid_argument(where + ": key '" + axis.key + "' (allowed: a configuration key such as k_s, lower-case letters, digits and _)");
  const std::string list = text.substr(equals + 1);
  axis.values = list.find(':') != std::string::npos ? range_values(list, where) : split(list, ',');
  for (std::size_t i = 0; i < axis.values.size(); ++i) {
    const std::string& v = axis.values[i];
    if (!made_of(v, ".+-_", true))
      throw std::invalid_argument(where + ": value '" + v + "' (allowed: letters, digits and . + - _, comma-separated)");
    if (std::find(axis.values.begin(), axis.values.begin() + i, v) != axis.values.begin() + i)
      throw std::invalid_argument(where + ": value " + v + " is listed twice (allowed: distinct values)");
  }
  return axis;
}

std::vector<SweepPoint> cartesian_product(const std::vector<SweepAxis>& axes) {
  for (std::size_t i = 0; i < axes.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (axes[i].key == axes[j].key)
        throw std::invalid_argument("--set " + axes[i].key + " is given twice (allowed: one --set per key)");
  std::vector<SweepPoint> points{{}};
  for (const SweepAxis& axis : axes) {
    std::vector<SweepPoint> grown;
    for (const SweepPoint& p : points)
      for (const std::string& v : axis.values) {
        grown.push_back(p);
        grown.back().emplace_back(axis.key, v);
      }
    points = std::move(grown);
  }
  return points;
}

}  // namespace rolldem
