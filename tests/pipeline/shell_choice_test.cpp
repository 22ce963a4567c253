// Shells judged as seen at the run's budget: kept where the decimation with
// them errs less from the layout's viewpoints, left out where it does not.
#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>

#include "meshprep/retopo/shells.h"
#include "projector/evaluate/silhouette.h"
#include "projector/pipeline/prepare.h"
#include "projector/pipeline/shell_choice.h"
#include "tests/test_util.h"

using namespace projector;

namespace {

meshprep::Mesh cubes(std::initializer_list<glm::dvec3> corners) {
  meshprep::Mesh m;
  for (const glm::dvec3& c : corners) m.append(testutil::make_cube(c, 1.0), glm::dmat4(1.0), 0);
  for (std::uint32_t f = 0; f < m.face_count(); ++f) m.face_source[f] = f;
  return m;
}

/// The pieces as given (not welded: the L's cubes would be one piece).
PrepareSetup as_given() {
  PrepareSetup s;
  s.clean = false;
  return s;
}

/// Union shells of the pieces as given.
PrepareSetup unions() {
  PrepareSetup s = as_given();
  s.shells = meshprep::shell_options_for("union");
  return s;
}

}  // namespace

TEST(ShellChoice, AShellIsKeptOnlyWhereItIsBetterAsSeen) {
  const Layout layout = testutil::layout_of({{4, 3, 5}, {-3, 2, -4}});
  // With room for every face, the L's cubes need no reduction (no error as
  // seen) and their union could not do better: it is left out, and the
  // cubes come back as they were.
  const meshprep::Mesh ell = cubes({{0, 0, 0}, {1, 0, 0}, {0, 0, 1}});
  PrepareOptions o;
  o.faces = 1000;
  o.cull = false;  // every face counts
  Preparer ample(ell, &layout, unions());
  const Prepared a = ample.take(o);  // the judging's runs are copies; the Preparer is spent after
  EXPECT_THROW(ample.run(o), std::logic_error);
  ASSERT_TRUE(a.shells.has_value());
  EXPECT_EQ(a.shells->unions, 1u) << *a.shells;
  EXPECT_EQ(a.shells->shells_not_better, 1u) << *a.shells;
  EXPECT_EQ(a.shells->faces_added, 0u) << *a.shells;
  EXPECT_EQ(a.mesh.face_count(), 36u);
  // Two cubes one inside the other but for a tenth, at 12 faces: kept
  // apart, one must go or both fold; their union is a box of 12 faces once
  // flattened, exact as seen, and it is kept.
  const meshprep::Mesh pair = cubes({{0, 0, 0}, {0.1, 0, 0}});
  o.faces = 12;
  Preparer tight(pair, &layout, unions());
  const Prepared t = tight.run(o);
  EXPECT_EQ(t.shells->shells_not_better, 0u) << *t.shells;
  EXPECT_EQ(t.shells->faces_replaced, 24u) << *t.shells;
  EXPECT_EQ(t.mesh.face_count(), 12u);
  SilhouetteOptions so;
  so.width = 256;
  const SilhouetteReport seen = silhouette(pair, t.mesh, layout, so);
  EXPECT_LT(seen.mean.wrong_surface + seen.mean.coverage_error, 1e-3) << seen;
  Preparer plain(pair, &layout, as_given());
  const SilhouetteReport unshelled = silhouette(pair, plain.run(o).mesh, layout, so);
  EXPECT_GT(unshelled.mean.wrong_surface + unshelled.mean.coverage_error, 0.01) << unshelled;
  // Every output face stands for input faces, every input face is listed.
  std::vector<char> listed(24, 0);
  for (std::size_t f = 0; f + 1 < t.decimate.sources_start.size(); ++f) {
    EXPECT_LT(t.decimate.sources_start[f], t.decimate.sources_start[f + 1]) << "face " << f;
    for (std::uint32_t k = t.decimate.sources_start[f]; k < t.decimate.sources_start[f + 1]; ++k)
      listed.at(t.decimate.sources[k]) = 1;
  }
  EXPECT_EQ(std::count(listed.begin(), listed.end(), 1), 24);
}

TEST(ShellChoice, TheChoiceNamesEachShellsErrorsAndNeedsAViewpoint) {
  const Layout layout = testutil::layout_of({{4, 3, 5}});
  meshprep::Mesh pair = cubes({{0, 0, 0}, {0.1, 0, 0}});
  const meshprep::ShellCandidates c = meshprep::find_shells(pair, meshprep::ViewingRegion(), {}, 12);
  ASSERT_EQ(c.shells.size(), 1u);
  meshprep::Mesh with = pair;
  meshprep::apply_shells(with, c);
  // The dense pair against itself (no error) and against its union.
  const ShellChoice same = choose_shells(pair, pair, with, c, layout);
  EXPECT_EQ(same.kept, 0u);
  EXPECT_EQ(same.error_without.at(0), 0.0);
  std::ostringstream os;
  os << same;
  EXPECT_NE(os.str().find("0 of 1 kept"), std::string::npos) << os.str();
  // A layout of views alone is judged from them; one of nothing is refused.
  Layout views = layout;
  views.views = {views.probes[0].position};
  views.probes.clear();
  // Against one cube alone (the other's outline lost) the union is better.
  const meshprep::Mesh one = cubes({{0, 0, 0}});
  const ShellChoice seen = choose_shells(pair, one, with, c, views);
  EXPECT_EQ(seen.kept, 1u) << seen;
  EXPECT_GT(seen.error_without.at(0), 0.0) << seen;
  EXPECT_EQ(seen.error_with.at(0), 0.0) << seen;
  Layout blind = views;
  blind.views.clear();
  EXPECT_THROW(choose_shells(pair, pair, with, c, blind), std::invalid_argument);
}
