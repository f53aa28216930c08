#include "core/io/tracking_io.h"

#include "core/io/json_reader.h"

namespace octoarm::io {
namespace {

nlohmann::json Points(const std::vector<Eigen::Vector2d>& points) {
  nlohmann::json out = nlohmann::json::array();
  for (const Eigen::Vector2d& p : points) out.push_back({p.x(), p.y()});
  return out;
}

std::vector<Eigen::Vector2d> ReadPoints(const JsonValue& value) {
  std::vector<Eigen::Vector2d> points;
  for (const JsonValue& item : value.Array()) points.push_back(item.Vector2());
  return points;
}

}  // namespace

nlohmann::json TrackedFrameToJson(const TrackedFrame& frame) {
  nlohmann::json marks_px = nlohmann::json::array(), marks_m = nlohmann::json::array();
  for (const FrameMark& mark : frame.marks) {
    marks_px.push_back({{"marker", mark.marker},
                        {"x", mark.position_px.x()},
                        {"y", mark.position_px.y()},
                        {"likelihood", mark.likelihood}});
    marks_m.push_back({{"marker", mark.marker},
                       {"x", mark.position_m.x()},
                       {"y", mark.position_m.y()},
                       {"likelihood", mark.likelihood}});
  }
  nlohmann::json f = {{"index", frame.index}, {"t", frame.t_s}, {"ok", frame.ok}};
  if (!frame.ok) f["reason"] = frame.reason;
  if (frame.tip_cut_px > 0) f["tip_cut_px"] = frame.tip_cut_px;
  f["base_px"] = {frame.base_px.x(), frame.base_px.y()};
  f["base_source"] = frame.base_source;
  f["centerline_px"] = Points(frame.centerline_px);
  f["centerline"] = Points(frame.centerline_m);
  f["markers_px"] = std::move(marks_px);
  f["markers"] = std::move(marks_m);
  return f;
}

nlohmann::json TrackToJson(const CenterlineTrack& track) {
  nlohmann::json frames = nlohmann::json::array();
  for (const TrackedFrame& frame : track.frames) frames.push_back(TrackedFrameToJson(frame));
  return {{"fps", track.fps}, {"frames", std::move(frames)}};
}

void WriteTrackFramesJson(const FrameSequence<TrackedFrame>& frames, TextSink& out) {
  out.text += '[';
  frames.ForEach([&](std::size_t k, const TrackedFrame& tracked) {
    if (k) out.text += ',';
    const nlohmann::json frame = TrackedFrameToJson(tracked);
    CheckAllFinite(frame, IndexPath("frames", k));
    out.text += DumpJson(frame);
    out.Spill();
  });
  out.text += ']';
}

namespace {

TrackedFrame ReadFrame(const JsonValue& frame_value) {
  JsonObject f(frame_value);
  TrackedFrame frame;
  frame.index = f.Required("index").Integer();
  frame.t_s = f.Required("t").Number();
  frame.ok = f.Required("ok").Boolean();
  frame.reason = f.String("reason", "");
  frame.tip_cut_px = f.Number("tip_cut_px", 0.0);
  if (const auto base = f.Optional("base_px")) frame.base_px = base->Vector2();
  frame.base_source = f.String("base_source", "");
  frame.centerline_px = ReadPoints(f.Required("centerline_px"));
  frame.centerline_m = ReadPoints(f.Required("centerline"));
  if (frame.centerline_px.size() != frame.centerline_m.size()) {
    frame_value.Fail("centerline_px and centerline must have the same number of points");
  }
  const std::vector<JsonValue> marks_px = f.Required("markers_px").Array();
  const std::vector<JsonValue> marks_m = f.Required("markers").Array();
  if (marks_px.size() != marks_m.size()) frame_value.Fail("markers_px and markers must list the same marks");
  for (std::size_t i = 0; i < marks_px.size(); ++i) {
    JsonObject px(marks_px[i]), m(marks_m[i]);
    FrameMark mark;
    mark.marker = px.Required("marker").Integer();
    mark.position_px = {px.Required("x").Number(), px.Required("y").Number()};
    mark.likelihood = px.Number("likelihood", 1.0);
    if (m.Required("marker").Integer() != mark.marker) marks_m[i].Fail("lists another marker than markers_px");
    mark.position_m = {m.Required("x").Number(), m.Required("y").Number()};
    m.Number("likelihood", 1.0);
    px.Finish();
    m.Finish();
    frame.marks.push_back(mark);
  }
  f.Finish();
  return frame;
}

}  // namespace

double ReadTrackFrames(const std::string& path, const std::function<void(TrackedFrame&&)>& frame) {
  const JsonSource source{path, {}};
  // Frame by frame: a long recording's tracking.json is never held whole.
  const nlohmann::json document =
      ReadJsonFileStreaming(path, path, "frames", [&](const nlohmann::json& value, std::size_t k) {
        frame(ReadFrame(JsonValue(value, source, IndexPath("frames", k))));
      });
  JsonObject root(JsonValue(document, source, ""));
  const JsonValue schema = root.Required("schema");
  if (schema.String() != "octoarm.tracking/1") {
    schema.Fail("expected \"octoarm.tracking/1\", got \"" + schema.String() + "\"");
  }
  // Provenance and the tracker's summary are for people; the track is below.
  for (const char* key : {"octoarm_version", "inputs", "summary", "stage", "stage_options"}) root.Optional(key);
  const double fps = root.Required("fps").Number();
  root.Required("frames").Array();
  root.Finish();
  return fps;
}

CenterlineTrack LoadTrack(const std::string& path) {
  CenterlineTrack track;
  track.fps = ReadTrackFrames(path, [&](TrackedFrame&& frame) { track.frames.push_back(std::move(frame)); });
  return track;
}

}  // namespace octoarm::io
