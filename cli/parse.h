// Small parsers shared by the commands (values CLI11 does not parse itself).
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace panoprep::cli {

/// "X,Y,Z" -> vector; throws UsageError naming `flag`.
glm::dvec3 parse_vec3(const std::string& text, const std::string& flag);
/// "a,b,c" -> {"a","b","c"} (empty items dropped).
std::vector<std::string> split_list(const std::string& text);

}  // namespace panoprep::cli
