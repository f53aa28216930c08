#include "compare/report.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

namespace octoarm::compare {
namespace {

// A bend track of one segment whose speeds are a bell, moving along x.
BendTrack Track(double rate_hz, double duration_s, double peak_s) {
  BendTrack track;
  track.main_segment = 0;
  for (int i = 0; i <= static_cast<int>(duration_s * rate_hz); ++i) {
    const double t = i / rate_hz, v = 0.15 * std::exp(-0.5 * std::pow((t - peak_s) / 0.12, 2));
    track.t_s.push_back(t);
    track.s_m.push_back(0.1 * t);
    track.x_m.push_back(0.05 * t);
    track.y_m.push_back(0.02 * t);
    track.segment.push_back(0);
    for (auto* speed : {&track.speed_m_per_s, &track.speed_filtered_m_per_s, &track.material_speed_m_per_s,
                        &track.material_speed_filtered_m_per_s, &track.base_relative_speed_m_per_s,
                        &track.base_relative_speed_filtered_m_per_s, &track.base_relative_material_speed_m_per_s,
                        &track.base_relative_material_speed_filtered_m_per_s}) {
      speed->push_back(v);
    }
  }
  return track;
}

// A straight arm bending a little more every frame.
ArmTrajectory Arm(int frames) {
  ArmTrajectory arm;
  for (int i = 0; i <= 20; ++i) arm.s_m.push_back(0.01 * i);
  for (int k = 0; k < frames; ++k) {
    ArmFrame f;
    f.t_s = 0.05 * k;
    for (double s : arm.s_m) {
      f.x_m.push_back(s);
      f.y_m.push_back(0);
      f.theta_rad.push_back(0);
      f.kappa_per_m.push_back(k * s);
      f.u.push_back(-0.001 * k);
    }
    arm.frames.push_back(f);
  }
  return arm;
}

// The Vega-Lite specs of a page, parsed.
std::vector<nlohmann::json> Specs(const std::string& html) {
  std::vector<nlohmann::json> specs;
  const std::string open = "<div class=\"vl\"", script = "<script type=\"application/json\">";
  for (std::size_t at = html.find(open); at != std::string::npos; at = html.find(open, at + 1)) {
    const std::size_t begin = html.find(script, at) + script.size();
    specs.push_back(nlohmann::json::parse(html.substr(begin, html.find("</script>", begin) - begin)));
  }
  return specs;
}

TEST(Report, InlinesThePlottingLibraryAndNamesNoUrl) {
  const BendTrack video = Track(30, 1.0, 0.4), simulated = Track(100, 1.0, 0.45);
  const ComparisonResult result = CompareProfiles(video, simulated).result.value();
  const ArmTrajectory arm = Arm(21);
  ReportInputs inputs;
  inputs.title = "bell";
  inputs.comparison = &result;
  inputs.experiment_arm = inputs.simulation_arm = &arm;
  inputs.experiment_bend = &video;
  inputs.simulation_bend = &simulated;
  const std::string html = RenderReportHtml(inputs);
  EXPECT_EQ(html.find("://"), std::string::npos);
  EXPECT_GT(html.size(), 500000u);  // the library inlined
  EXPECT_NE(html.find("vegaEmbed"), std::string::npos);
  // Two speed plots, two kymographs, the bend path; no frames given, no slider.
  const std::vector<nlohmann::json> specs = Specs(html);
  ASSERT_EQ(specs.size(), 5u);
  EXPECT_EQ(specs[2]["layer"].size(), 3u);  // kappa(s, t), the bend path and the slider's time
  EXPECT_EQ(html.find("class=\"scrub\""), std::string::npos);
}

TEST(Report, FramesGiveSixInstantsAndASliderOverAllOfThem) {
  const BendTrack video = Track(30, 1.0, 0.4);
  const ComparisonResult result = CompareProfiles(video, video).result.value();
  const ArmTrajectory arm = Arm(21);
  ReportInputs inputs;
  inputs.comparison = &result;
  inputs.simulation_arm = &arm;
  for (int k = 0; k < 10; ++k) inputs.frames.push_back({0.1 * k, "AAAA"});
  const std::string html = RenderReportHtml(inputs);
  const std::string instants = html.substr(html.find("class=\"instants\""));
  int images = 0;
  for (std::size_t at = instants.find("<img"); at < instants.find("class=\"scrub\"");
       at = instants.find("<img", at + 1))
    ++images;
  EXPECT_EQ(images, 6);
  const std::string script = "<script type=\"application/json\">";
  const std::size_t begin = html.find(script, html.find("class=\"scrub\"")) + script.size();
  const nlohmann::json frames = nlohmann::json::parse(html.substr(begin, html.find("</script>", begin) - begin));
  ASSERT_EQ(frames.size(), 10u);
  EXPECT_DOUBLE_EQ(frames[3]["t"], 0.3);
  EXPECT_NE(frames[3]["sim"].get<std::string>().find("<svg"), std::string::npos);
}

TEST(Report, ALongRecordingsStridedFramesDrawTheKymographOfAllItsFrames) {
  // 300 frames: the kymograph draws every third. Given only those (as the
  // app reads a long recording) and the largest |kappa| of all frames, the
  // page draws the same map; that largest |kappa| is in frame 299, which is
  // not among them.
  const BendTrack video = Track(30, 1.0, 0.4);
  const ComparisonResult result = CompareProfiles(video, video).result.value();
  const ArmTrajectory whole = Arm(300);
  const std::size_t stride = KymographStride(whole.frames.size());
  ASSERT_EQ(stride, 3u);
  ArmTrajectory strided;
  strided.s_m = whole.s_m;
  double kappa_max = 0;
  for (std::size_t k = 0; k < whole.frames.size(); ++k) {
    for (double kappa : whole.frames[k].kappa_per_m) kappa_max = std::max(kappa_max, std::abs(kappa));
    if (k % stride == 0) strided.frames.push_back(whole.frames[k]);
  }
  ReportInputs inputs;
  inputs.comparison = &result;
  inputs.experiment_arm = &whole;
  const std::vector<nlohmann::json> from_whole = Specs(RenderReportHtml(inputs));
  inputs.experiment_arm = &strided;
  inputs.experiment_kappa_max = kappa_max;
  const std::vector<nlohmann::json> from_strided = Specs(RenderReportHtml(inputs));
  ASSERT_EQ(from_whole.size(), from_strided.size());
  ASSERT_EQ(from_whole.size(), 3u);  // two speed plots and the video's kymograph
  EXPECT_EQ(from_whole[2], from_strided[2]);
  EXPECT_EQ(from_whole[2]["layer"][0]["encoding"]["color"]["scale"]["domain"][1].get<double>(), 59.8);
  inputs.experiment_kappa_max = 0;  // without it, the scale would be the strided frames' own
  EXPECT_NE(Specs(RenderReportHtml(inputs))[2], from_whole[2]);
}

TEST(LinePlot, EqualAxesGiveOneUnitTheSameLength) {
  const std::vector<nlohmann::json> specs =
      Specs(LinePlot("path", "x", "y", {{"a", "#000", "4 3", {0, 1}, {0, 0.1}}}, /*equal_axes=*/true));
  ASSERT_EQ(specs.size(), 1u);
  const nlohmann::json& x = specs[0]["encoding"]["x"]["scale"]["domain"];
  const nlohmann::json& y = specs[0]["encoding"]["y"]["scale"]["domain"];
  const double per_px_x = (x[1].get<double>() - x[0].get<double>()) / specs[0]["width"].get<double>();
  const double per_px_y = (y[1].get<double>() - y[0].get<double>()) / specs[0]["height"].get<double>();
  EXPECT_NEAR(per_px_x, per_px_y, 1e-4 * per_px_x);  // six digits in the spec
  EXPECT_EQ(specs[0]["encoding"]["strokeDash"]["scale"]["range"][0], nlohmann::json({4, 3}));
}

TEST(LinePlot, ANonFiniteValueIsNullAndTextCannotEndTheScript) {
  const std::string div = LinePlot("a </script> title", "x", "y", {{"a", "#000", "", {0, 1}, {NAN, 1}}});
  EXPECT_EQ(div.find("a </script>"), std::string::npos);
  const std::vector<nlohmann::json> specs = Specs(div);
  ASSERT_EQ(specs.size(), 1u);
  EXPECT_EQ(specs[0]["title"], "a </script> title");
  EXPECT_TRUE(specs[0]["data"]["values"][0]["y"][0].is_null());
}

TEST(Index, SortableWithAProfilePlotPerComparedSession) {
  IndexRow compared;
  compared.session = "one";
  compared.report_link = "one/report.html";
  compared.experiment_profile.t_norm = compared.simulation_profile.t_norm = {0, 0.5, 1};
  compared.experiment_profile.speed_norm = compared.simulation_profile.speed_norm = {0.1, 1, 0.1};
  IndexRow failed;
  failed.session = "two";
  failed.error = "no video";
  const std::string html = RenderIndexHtml("sessions", {compared, failed});
  EXPECT_NE(html.find("<table class=\"sortable\">"), std::string::npos);
  EXPECT_NE(html.find("href=\"one/report.html\""), std::string::npos);
  EXPECT_NE(html.find("failed: no video"), std::string::npos);
  const std::vector<nlohmann::json> specs = Specs(html);
  ASSERT_EQ(specs.size(), 1u);
  EXPECT_EQ(specs[0]["data"]["values"][1]["v"], nlohmann::json({0.1, 1, 0.1}));
}

}  // namespace
}  // namespace octoarm::compare
