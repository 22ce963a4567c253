// The sweep's settings, its Pareto front and its CSV.
#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>

#include "projector/pipeline/sweep.h"

using namespace projector;

namespace {

SweepRow row(double seconds, double psnr) {
  SweepRow r;
  r.seconds = seconds;
  r.ws_psnr_db = psnr;
  return r;
}

}  // namespace

TEST(Sweep, TheParetoFrontKeepsWhatNoCheaperSettingBeats) {
  // (seconds, WS-PSNR): the 2 s / 30 dB point is beaten by 1 s / 31 dB, the
  // 4 s / 33 dB one by 3 s / 34 dB; a tie in cost keeps the better one.
  const std::vector<SweepRow> rows = {row(2, 30), row(1, 31), row(3, 34), row(4, 33), row(5, 40), row(5, 35)};
  const std::vector<std::size_t> front = pareto_front(rows);
  EXPECT_EQ(front, (std::vector<std::size_t>{1, 2, 4}));
  const std::string svg = sweep_svg(rows);
  std::size_t circles = 0, filled = 0;
  for (std::size_t at = svg.find("<circle"); at != std::string::npos; at = svg.find("<circle", at + 1)) ++circles;
  for (std::size_t at = svg.find("fill=\"#c33\""); at != std::string::npos; at = svg.find("fill=\"#c33\"", at + 1))
    ++filled;
  EXPECT_EQ(circles, rows.size());
  EXPECT_EQ(filled, front.size());
}

TEST(Sweep, SettingsAreValidatedBeforeAnythingRuns) {
  EXPECT_NO_THROW(validate_sweep({{"faces", {"100", "2000"}},
                                  {"cull", {"off", "on"}},
                                  {"depth-res", {"256"}},
                                  {"depth-kind", {"latlong", "cubemap"}},
                                  {"depth-encoding", {"f32", "f16", "u16", "rgba8"}},
                                  {"visibility", {"depth", "ray"}},
                                  {"probes", {"2"}},
                                  {"spp", {"1", "4"}}}));
  const std::pair<std::vector<SweepParam>, std::string> bad[] = {
      {{{"probe", {"2"}}}, "unknown parameter 'probe'"},
      {{{"probes", {"1"}}}, "'1' is not an integer of at least 2"},
      {{{"faces", {"12x"}}}, "'12x' is not an integer"},
      {{{"depth-res", {"257"}}}, "must be even"},
      {{{"depth-kind", {"sphere"}}}, "depth-kind: 'sphere'"},
      {{{"cull", {"1"}}}, "cull: '1' (off | on)"},
      {{{"spp", {"1"}}, {"spp", {"2"}}}, "spp is given twice"},
      {{{"spp", {}}}, "spp has no values"},
  };
  for (const auto& [params, message] : bad) {
    try {
      validate_sweep(params);
      ADD_FAILURE() << "accepted: " << message;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
}

TEST(Sweep, TheCsvHasTheParametersThenTheMeasuresAndLeavesUnmeasuredEmpty) {
  SweepRow r = row(1.5, 28.25);
  r.values = {"ray", "4"};
  r.faces = 1234;
  r.peak_mb = 100;
  r.fallback_fraction = 0.01;
  const std::string csv = sweep_csv({{"visibility", {"ray"}}, {"spp", {"4"}}}, {r});
  EXPECT_EQ(csv,
            "visibility,spp,seconds,peak_mb,faces,ws_psnr_db,wrong_surface,contour_chamfer_deg,fallback_fraction\n"
            "ray,4,1.5,100,1234,28.25,,,0.01\n");
  std::ostringstream s;
  s << r;
  EXPECT_EQ(s.str(), "SweepRow[ray 4: 1.5 s, 100 MB, 1234 faces, WS-PSNR 28.25 dB, fallback 0.01, no dense mesh]");
  r.wrong_surface = 0.001, r.contour_chamfer_deg = 0.25;
  std::ostringstream d;
  d << r;
  EXPECT_NE(d.str().find("wrong surface 0.001, chamfer 0.25 deg]"), std::string::npos) << d.str();
}
