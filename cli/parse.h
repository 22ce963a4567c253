// Small parsers shared by the commands (values CLI11 does not parse itself).
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <glm/glm.hpp>

#include "meshprep/util/enum_names.h"
#include "projector/render/blend_weights.h"
#include "projector/render/reproject.h"

namespace panoprep::cli {

/// "X,Y,Z" -> vector; throws UsageError naming `flag`.
glm::dvec3 parse_vec3(const std::string& text, const std::string& flag);
/// "a,b,c" -> {"a","b","c"} (empty items dropped).
std::vector<std::string> split_list(const std::string& text);

/// An option whose value is one of `table`'s names, parsed into `value`
/// (which must outlive the parse); the help shows `what`, the names and
/// `value`'s name as the default.
template <class E, std::size_t N>
CLI::Option* add_choice(CLI::App* sub, const std::string& flag, E& value, const std::string& what,
                        const meshprep::EnumTable<E, N>& table) {
  return sub
      ->add_option_function<std::string>(
          flag, [&value, &table](const std::string& s) { meshprep::enum_parse(table, s, value); },
          what + ": " + meshprep::enum_list(table))
      ->default_str(meshprep::enum_name(table, value))
      ->check(CLI::IsMember(meshprep::enum_names(table)));
}

/// --blend-agree and --blend-detail: a blend's weights by how its
/// candidates agree (projector/render/blend_weights.h), into `a`.
void add_agreement_options(CLI::App* sub, projector::BlendAgreement& a);

/// --reproject R: with the layout's scene depth maps, lookups follow the
/// viewer's ray within +- R of the hit's distance (projector/render/reproject.h).
void add_reproject_option(CLI::App* sub, double& range);

}  // namespace panoprep::cli
