#include "cli/parse.h"

#include <cmath>
#include <sstream>

#include "cli/command.h"

namespace panoprep::cli {

glm::dvec3 parse_vec3(const std::string& text, const std::string& flag) {
  const std::vector<std::string> parts = split_list(text);
  glm::dvec3 v;
  if (parts.size() != 3) throw UsageError(flag + " wants X,Y,Z, got '" + text + "'");
  for (int i = 0; i < 3; ++i) {
    std::size_t used = 0;
    try {
      v[i] = std::stod(parts[i], &used);
    } catch (...) {
      used = 0;
    }
    if (used != parts[i].size() || !std::isfinite(v[i]))
      throw UsageError(flag + ": '" + parts[i] + "' is not a number");
  }
  return v;
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

}  // namespace panoprep::cli
