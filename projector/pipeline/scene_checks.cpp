#include "projector/pipeline/scene_checks.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <ostream>
#include <sstream>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include "meshprep/algo/closest_point.h"
#include "meshprep/algo/sphere_points.h"
#include "meshprep/error.h"
#include "projector/render/renderer.h"
#include "projector/scene/viewing_region.h"

namespace projector {

std::ostream& operator<<(std::ostream& os, const SceneCheckOptions& o) {
  return os << "SceneCheckOptions[clearance " << o.min_clearance_fraction << " of the diagonal, inside by "
            << o.inside_rays << " rays at " << o.inside_fraction << ", coverage from " << o.coverage_viewpoints
            << " viewpoints at " << o.coverage_width << " px]";
}

std::ostream& operator<<(std::ostream& os, const PointSurroundings& s) {
  return os << "PointSurroundings[clearance " << s.clearance << " m, " << s.hits << " of " << s.rays << " rays hit, "
            << s.back_hits << " from behind" << (s.inside ? ", inside" : "") << "]";
}

namespace {

std::string metres(double m) {
  std::ostringstream s;
  s.precision(3);
  s << m << " m";
  return s.str();
}

std::string vec_text(const glm::dvec3& p) {
  std::ostringstream s;
  s.precision(6);
  s << "(" << p.x << ", " << p.y << ", " << p.z << ")";
  return s.str();
}

/// A check whose value counts problems (limit 0).
DropCheck count_check(const char* code, const std::vector<std::string>& fails, const std::vector<std::string>& warns,
                      const std::string& ok) {
  DropCheck c{code, CheckStatus::Pass, double(fails.size() + warns.size()), 0, ok};
  if (fails.empty() && warns.empty()) return c;
  c.status = fails.empty() ? CheckStatus::Warn : CheckStatus::Fail;
  c.message.clear();
  for (const auto* list : {&fails, &warns})
    for (const std::string& m : *list) c.message += (c.message.empty() ? "" : "; ") + m;
  return c;
}

}  // namespace

struct SceneChecker::Impl {
  const meshprep::Mesh& dense;
  const Layout& layout;
  SceneCheckOptions opt;
  double diagonal = 0;
  std::unique_ptr<MultiProbeRenderer> renderer;  ///< exact visibility; owns the ray scene
};

SceneChecker::SceneChecker(const meshprep::Mesh& dense, const Layout& layout, const SceneCheckOptions& opt)
    : impl_(new Impl{dense, layout, opt, 0.0, nullptr}) {
  const meshprep::Box3 b = dense.bounds();
  impl_->diagonal = b.empty() ? 0.0 : glm::length(b.max - b.min);
  RendererOptions ro;
  ro.visibility = Visibility::Ray;
  // Coverage needs visibility alone: every probe gets a plain 2 x 1 image,
  // so that any probe that sees a point can take it and a fallback means
  // exactly that no probe sees it.
  impl_->renderer = std::make_unique<MultiProbeRenderer>(
      dense, layout, std::vector<ProbeImage>(layout.probes.size(), ProbeImage(Image(2, 1, 3, 1.0f))),
      std::vector<DepthMap>{}, ro);
}

SceneChecker::~SceneChecker() = default;

double SceneChecker::min_clearance() const { return impl_->opt.min_clearance_fraction * impl_->diagonal; }

namespace {
/// The inside test of `s.rays` rays from `p` through `scene`.
void cast_rays(const RayScene& scene, const glm::dvec3& p, const SceneCheckOptions& opt, PointSurroundings& s) {
  for (const glm::dvec3& d : meshprep::fibonacci_sphere(opt.inside_rays)) {
    ++s.rays;
    const Hit h = scene.intersect(p, d);
    if (!h.hit()) continue;
    ++s.hits;
    s.back_hits += glm::dot(glm::dvec3(h.normal), d) > 0;
  }
  s.inside = s.rays > 0 && s.hits >= opt.inside_fraction * s.rays && s.back_hits >= opt.inside_fraction * s.hits;
}

/// The exact distance from `p` to the nearest face of `m` (+inf: none).
double clearance(const meshprep::Mesh& m, const glm::dvec3& p) {
  const double d2 = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, m.faces.size(), 4096), std::numeric_limits<double>::infinity(),
      [&](const tbb::blocked_range<std::size_t>& r, double best) {
        for (std::size_t f = r.begin(); f < r.end(); ++f) {
          const glm::uvec3 t = m.faces[f];
          const glm::dvec3 q =
              meshprep::closest_point_on_triangle(p, m.positions[t.x], m.positions[t.y], m.positions[t.z]);
          best = std::min(best, glm::dot(q - p, q - p));
        }
        return best;
      },
      [](double a, double b) { return std::min(a, b); });
  return std::sqrt(d2);
}
}  // namespace

PointSurroundings SceneChecker::surroundings(const glm::dvec3& p) const {
  PointSurroundings s;
  s.clearance = clearance(impl_->dense, p);
  cast_rays(impl_->renderer->scene(), p, impl_->opt, s);
  return s;
}

DropCheck SceneChecker::probe_images() const {
  std::vector<std::string> fails, warns, unnamed;
  int width = 0, height = 0;
  std::string first;
  for (const Probe& p : impl_->layout.probes) {
    if (p.color.empty()) {
      unnamed.push_back(p.name);
      continue;
    }
    Image im;
    try {
      im = read_image(p.color);
    } catch (const meshprep::InputError& e) {
      fails.push_back("probe " + p.name + ": " + e.what());
      continue;
    }
    const std::string where = "probe " + p.name + " (" + p.color + ")";
    if (im.width != 2 * im.height) {
      fails.push_back(where + " is " + std::to_string(im.width) + " x " + std::to_string(im.height) +
                      ", not 2:1 (an equirect 360 image)");
      continue;
    }
    if (first.empty()) {
      first = p.name, width = im.width, height = im.height;
    } else if (im.width != width || im.height != height) {
      fails.push_back(where + " is " + std::to_string(im.width) + " x " + std::to_string(im.height) + ", probe " +
                      first + "'s " + std::to_string(width) + " x " + std::to_string(height) +
                      ": render every probe at one size");
    }
  }
  if (!unnamed.empty()) {
    std::string names;
    for (const std::string& n : unnamed) names += (names.empty() ? "" : ", ") + n;
    warns.push_back(std::to_string(unnamed.size()) + " of " + std::to_string(impl_->layout.probes.size()) +
                    " probes name no colour image (" + names +
                    "): they cannot colour anything; render them (or bake-reference for a stand-in)");
  }
  DropCheck c = count_check("probe_image", fails, warns, "every probe's colour image is readable, 2:1 and finite");
  if (c.status == CheckStatus::Pass && width > 0)
    c.message += ", " + std::to_string(width) + " x " + std::to_string(height);
  return c;
}

DropCheck SceneChecker::probe_placement() const {
  const Layout& l = impl_->layout;
  const double need = min_clearance();
  std::vector<std::string> fails, warns;
  for (const Probe& p : l.probes) {
    const std::string name = "probe " + p.name + " at " + vec_text(p.position);
    const PointSurroundings s = surroundings(p.position);
    if (s.inside) {
      fails.push_back(name + " is inside a closed object (" + std::to_string(s.back_hits) + " of " +
                      std::to_string(s.rays) + " rays meet a surface from behind): move it out");
      continue;
    }
    if (s.clearance < need)
      fails.push_back(name + " is " + metres(s.clearance) + " from a surface, nearer than " + metres(need) + " (" +
                      std::to_string(impl_->opt.min_clearance_fraction) +
                      " of the scene): its image sees that surface at grazing angles; move it away");
    if (!l.walk_volumes.empty() && std::none_of(l.walk_volumes.begin(), l.walk_volumes.end(),
                                                [&](const Volume& v) { return v.contains(p.position); }))
      warns.push_back(name + " is outside every walk volume: no viewer stands there; move it where viewers walk");
  }
  return count_check(
      "probe_placement", fails, warns,
      "every probe stands clear of surfaces" + std::string(l.walk_volumes.empty() ? "" : ", inside a walk volume"));
}

bool SceneChecker::inside(const glm::dvec3& p) const {
  PointSurroundings s;
  cast_rays(impl_->renderer->scene(), p, impl_->opt, s);
  return s.inside;
}

std::vector<glm::dvec3> SceneChecker::viewpoints() const {
  const Layout& l = impl_->layout;
  std::vector<glm::dvec3> points;
  for (const glm::dvec3& p : l.views)
    if (!inside(p)) points.push_back(p);
  for (const glm::dvec3& p : sample_viewing_region(l, impl_->opt.coverage_viewpoints, impl_->opt.seed))
    if (!inside(p)) points.push_back(p);
  return points;
}

const MultiProbeRenderer& SceneChecker::renderer() const { return *impl_->renderer; }

CoverageResult SceneChecker::coverage(double limit) const {
  CoverageResult r;
  const std::vector<glm::dvec3> points = viewpoints();
  RenderOptions ro;
  ro.mode = ViewMode::VisibleCount;  // red where no probe sees
  double sum = 0;
  r.worst_fraction = -1;
  for (const glm::dvec3& p : points) {
    Camera cam;
    cam.position = p;
    cam.width = impl_->opt.coverage_width;
    RenderResult res = impl_->renderer->render(cam, ro);
    ++r.viewpoints;
    sum += res.fallback_fraction;
    if (res.fallback_fraction > r.worst_fraction) {
      r.worst_fraction = res.fallback_fraction;
      r.worst = p;
      r.picture = rgb_only(res.image);
    }
  }
  r.worst_fraction = std::max(r.worst_fraction, 0.0);
  const double value = r.viewpoints ? sum / double(r.viewpoints) : 0.0;
  r.check = {"coverage", CheckStatus::Pass, value, limit, ""};
  std::ostringstream m;
  m.precision(3);
  if (r.viewpoints == 0) {
    r.check.status = CheckStatus::Warn;
    m << "no viewpoint outside closed objects to judge coverage from: give the layout views or walk volumes";
  } else {
    const bool close = value > limit * 0.9;
    r.check.status = value > limit ? CheckStatus::Fail : close ? CheckStatus::Warn : CheckStatus::Pass;
    m << 100 * value << " % of the surface seen from " << r.viewpoints << " viewpoints is seen by no probe";
    if (r.check.status != CheckStatus::Pass)
      m << " (" << 100 * r.worst_fraction << " % from " << vec_text(r.worst)
        << ", red in the coverage picture): add a probe that sees it";
  }
  r.check.message = m.str();
  return r;
}

}  // namespace projector
