// The panel's model: built from stream messages as the trial sends them,
// totals from the judged routes, a malformed message named, not a crash.
#include <gtest/gtest.h>

#include "panel/panel_model.h"

namespace mearm::panel {
namespace {

stream::Message M(nlohmann::json h, std::vector<unsigned char> bytes = {}) { return {std::move(h), std::move(bytes)}; }

nlohmann::json Record(int route, const std::string& step, std::optional<bool> success) {
  return {{"route", route}, {"object", 0}, {"color", "blue"}, {"step", step}, {"target_cm", {1, 2, 3}},
          {"iterations", 60}, {"start_s", 1.5}, {"end_s", 5.0}, {"status", "converged"}, {"object_name", "obj01_blue"},
          {"err_cm", {0.3, 0.0, -0.4}}, {"success", success ? nlohmann::json(*success) : nlohmann::json(nullptr)},
          {"csv", "0,0,blue\n"}};
}

TEST(PanelModel, EventsBuildTheViewTheUiDraws) {
  PanelModel m;
  m.Apply(M({{"type", "start"}, {"scene", "paper12"}, {"backend", "sim"}}, {1, 2, 3}));
  m.Apply(M({{"type", "frame"}, {"w", 2}, {"h", 1},
             {"detections", {{{"color", "blue"}, {"u_px", 1.0}, {"v_px", 0.5}, {"area_px", 800},
                              {"bbox_px", {0, 0, 2, 1}}, {"xy_cm", {4.0, 50.0}}}}}},
            {1, 2, 3, 4, 5, 6}));
  for (int k = 1; k <= 3; ++k) {
    m.Apply(M({{"type", "iteration"}, {"route", 1}, {"object", 0}, {"k", k}, {"color", "blue"}, {"step", "pick"},
               {"target_cm", {4, 50, 12.73}}, {"s_cm", {0, 40, 20}}, {"true_s_cm", {0, 40.1, 20}},
               {"commanded_deg", {90, 90, -90, 30, 60}}, {"measured_deg", {89, 90, -90, 30, 60}},
               {"error_cm", 10.0 / k}, {"t_s", 0.072 * k}}));
  }
  m.Apply(M({{"type", "route"}, {"record", Record(1, "pick", std::nullopt)}}));
  m.Apply(M({{"type", "judged"}, {"record", Record(0, "pick", true)}}));
  m.Apply(M({{"type", "paused"}, {"paused", true}}));
  const PanelState s = m.State();
  EXPECT_TRUE(s.started);
  EXPECT_EQ(m.Model(), (std::vector<unsigned char>{1, 2, 3}));
  EXPECT_EQ(s.frame_w, 2);
  EXPECT_EQ(m.Frame().size(), 6u);
  ASSERT_EQ(s.detections.size(), 1u);
  EXPECT_EQ((*s.detections[0].xy_cm)[1], 50.0);
  ASSERT_TRUE(s.live);
  EXPECT_EQ(s.live->k, 3);
  ASSERT_EQ(s.error_series.size(), 1u);
  EXPECT_FLOAT_EQ(s.error_series[0][2], 10.0f / 3);
  EXPECT_EQ(s.path_s_cm.size(), 3u);
  EXPECT_EQ(s.path_s_cm[0][1], 40.1);  // the physics' s where it is known
  ASSERT_EQ(s.routes.size(), 1u);
  EXPECT_EQ(s.routes[0].route, 1);  // the judged record took the route's place and number
  EXPECT_EQ(s.routes[0].success, true);
  EXPECT_NEAR(s.routes[0].err_xyz_cm, 0.5, 1e-12);
  ASSERT_EQ(s.totals.size(), 1u);
  EXPECT_EQ(s.totals[0].second.picked, 1);
  EXPECT_EQ(s.totals[0].second.placed, 0);
  EXPECT_TRUE(s.paused);
  m.Reset();
  EXPECT_FALSE(m.State().started);
}

TEST(PanelModel, AMalformedMessageIsNamedAndTheRestKept) {
  PanelModel m;
  m.Apply(M({{"type", "state"}, {"t_s", 2.0}, {"qpos", {0.1}}, {"s_cm", {1, 2, 3}}}));
  m.Apply(M({{"type", "state"}, {"t_s", "soon"}}));
  m.Apply(M({{"type", "frame"}, {"w", 640}, {"h", 480}, {"detections", nlohmann::json::array()}}, {1, 2}));
  m.Apply(M({{"type", "from a newer trial"}}));
  const PanelState s = m.State();
  EXPECT_EQ(s.sim_s, 2.0);
  EXPECT_EQ(s.frame_version, 0);
  EXPECT_NE(s.stream_error.find("event stream: a 'state' message the panel cannot read"), std::string::npos)
      << s.stream_error;
}

}  // namespace
}  // namespace mearm::panel
