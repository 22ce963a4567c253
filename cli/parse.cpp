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

void add_agreement_options(CLI::App* sub, projector::BlendAgreement& a) {
  sub->add_option("--blend-agree", a.agree,
                  "With --blend K > 1: the colour distance (linear, 0-1) at which a probe disagreeing with the best "
                  "loses weight (0: plain unstructured-lumigraph weights)")
      ->capture_default_str()
      ->check(CLI::Range(0.0f, projector::kMaxBlendAgree));
  sub->add_option("--blend-detail", a.detail,
                  "With --blend-agree: how much the images' local detail widens that distance")
      ->capture_default_str()
      ->check(CLI::Range(0.0f, projector::kMaxBlendDetail));
}

void add_reproject_option(CLI::App* sub, double& range) {
  sub->add_option("--reproject", range,
                  "With the layout's scene_depth maps: each probe's lookup moves to where its scene depth meets the "
                  "viewer's ray, searched within +- this fraction of the hit's distance (0: off; e.g. 0.1)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, projector::kMaxReprojectRange));
}

}  // namespace panoprep::cli
