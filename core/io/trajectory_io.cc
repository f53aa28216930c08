#include "core/io/trajectory_io.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "core/error.h"
#include "core/io/json_reader.h"
#include "core/io/output_writer.h"

namespace octoarm::io {

namespace {

// Appends a finite number; throws naming its JSON path otherwise.
void AppendFinite(double value, int digits, std::size_t frame, const char* key, std::ptrdiff_t index,
                  std::string& out) {
  if (!std::isfinite(value)) {
    std::string path = "frames[" + std::to_string(frame) + "]." + key;
    if (index >= 0) path += "[" + std::to_string(index) + "]";
    throw std::runtime_error("refusing to write a non-finite number at " + path);
  }
  AppendJsonNumber(value, digits, out);
}

void AppendArray(const std::vector<double>& values, int digits, std::size_t frame, const char* key, std::string& out) {
  out += '[';
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) out += ',';
    AppendFinite(values[i], digits, frame, key, static_cast<std::ptrdiff_t>(i), out);
  }
  out += ']';
}

}  // namespace

void WriteFramesJson(const FrameSequence<ArmFrame>& frames, int significant_digits,
                     const std::vector<FrameMember>& extra, TextSink& sink) {
  const int digits = significant_digits;
  std::string& out = sink.text;
  out += '[';
  using Append = std::function<void(std::string&)>;
  std::vector<std::pair<std::string_view, Append>> members;
  frames.ForEach([&](std::size_t k, const ArmFrame& frame) {
    members.clear();
    auto array = [&](const char* key, const std::vector<double>& values) {
      members.emplace_back(key, [&values, digits, k, key](std::string& o) { AppendArray(values, digits, k, key, o); });
    };
    members.emplace_back("t", [&](std::string& o) { AppendFinite(frame.t_s, digits, k, "t", -1, o); });
    array("x", frame.x_m);
    array("y", frame.y_m);
    array("theta", frame.theta_rad);
    array("kappa", frame.kappa_per_m);
    MuscleSplit split;
    if (!frame.u.empty()) {
      split = SplitLongitudinalMuscles(frame.u);
      array("u", frame.u);
      array("muscle_top", split.top);
      array("muscle_bottom", split.bottom);
    }
    if (frame.has_target) {
      members.emplace_back("s_bar", [&](std::string& o) { AppendFinite(frame.s_bar_m, digits, k, "s_bar", -1, o); });
      members.emplace_back("target", [&](std::string& o) {
        o += '[';
        AppendFinite(frame.target_m.x(), digits, k, "target", 0, o);
        o += ',';
        AppendFinite(frame.target_m.y(), digits, k, "target", 1, o);
        o += ']';
      });
    }
    for (const FrameMember& member : extra) {
      members.emplace_back(member.key, [&member, k, digits](std::string& o) { member.append(k, digits, o); });
    }
    // The order of a JSON tree's members (std::map), as every other output.
    std::sort(members.begin(), members.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    if (k) out += ',';
    out += '{';
    for (std::size_t m = 0; m < members.size(); ++m) {
      if (m) out += ',';
      out += '"';
      out += members[m].first;
      out += "\":";
      members[m].second(out);
    }
    out += '}';
    sink.Spill();
  });
  out += ']';
}

nlohmann::json BendToJson(const BendTrack& bend) {
  const bool found = bend.main_segment >= 0;
  auto if_found = [&](auto value) { return found ? nlohmann::json(value) : nlohmann::json(nullptr); };
  nlohmann::json out = {{"t", bend.t_s},
                        {"s", bend.s_m},
                        {"s_peak", bend.s_peak_m},
                        {"x", bend.x_m},
                        {"y", bend.y_m},
                        {"kappa", bend.kappa_per_m},
                        {"segment", bend.segment},
                        {"speed", bend.speed_m_per_s},
                        {"speed_filtered", bend.speed_filtered_m_per_s},
                        {"arclength_speed", bend.arclength_speed_m_per_s},
                        {"material_speed", bend.material_speed_m_per_s},
                        {"material_speed_filtered", bend.material_speed_filtered_m_per_s},
                        {"speed_base_relative", bend.base_relative_speed_m_per_s},
                        {"speed_base_relative_filtered", bend.base_relative_speed_filtered_m_per_s},
                        {"material_speed_base_relative", bend.base_relative_material_speed_m_per_s},
                        {"material_speed_base_relative_filtered", bend.base_relative_material_speed_filtered_m_per_s},
                        {"main_segment", if_found(bend.main_segment)},
                        {"peak_speed", if_found(bend.peak_speed_m_per_s)},
                        {"peak_time", if_found(bend.peak_time_s)},
                        {"onset_time", if_found(bend.onset_time_s)},
                        {"end_time", if_found(bend.end_time_s)}};
  if (!found) out["reason"] = bend.reason;
  return out;
}

BendTrack LoadBend(const std::string& path) {
  // The frames are parsed past, never held: a long recording's file is mostly frames.
  const nlohmann::json document =
      ReadJsonFileStreaming(path, path, "frames", [](const nlohmann::json&, std::size_t) {});
  const JsonSource source{path, {}};
  const JsonValue root(document, source, "");
  if (!document.is_object() || !document.contains("bend")) root.Fail("has no bend track (field bend)");
  const JsonValue bend(document.at("bend"), source, "bend");
  if (!bend.raw().is_object()) bend.Fail("expected an object");
  auto field = [&](const char* key) {
    const auto it = bend.raw().find(key);
    if (it == bend.raw().end())
      JsonValue(nlohmann::json(), source, ChildPath("bend", key)).Fail("required field is missing");
    return JsonValue(*it, source, ChildPath("bend", key));
  };
  auto numbers = [&](const char* key) {
    std::vector<double> out;
    for (const JsonValue& item : field(key).Array()) out.push_back(item.Number());
    return out;
  };
  BendTrack track;
  track.t_s = numbers("t");
  track.s_m = numbers("s");
  // s_peak is optional: without it the frames' peaks are taken as the bend point.
  track.s_peak_m = bend.raw().contains("s_peak") ? numbers("s_peak") : track.s_m;
  track.x_m = numbers("x");
  track.y_m = numbers("y");
  track.kappa_per_m = numbers("kappa");
  for (const JsonValue& item : field("segment").Array()) track.segment.push_back(item.Integer());
  track.speed_m_per_s = numbers("speed");
  track.speed_filtered_m_per_s = numbers("speed_filtered");
  track.arclength_speed_m_per_s = numbers("arclength_speed");
  track.material_speed_m_per_s = numbers("material_speed");
  track.material_speed_filtered_m_per_s = numbers("material_speed_filtered");
  // The base-relative speeds are optional: without them the base is taken as fixed (they equal the lab ones).
  auto numbers_or = [&](const char* key, const std::vector<double>& fallback) {
    return bend.raw().contains(key) ? numbers(key) : fallback;
  };
  track.base_relative_speed_m_per_s = numbers_or("speed_base_relative", track.speed_m_per_s);
  track.base_relative_speed_filtered_m_per_s = numbers_or("speed_base_relative_filtered", track.speed_filtered_m_per_s);
  track.base_relative_material_speed_m_per_s = numbers_or("material_speed_base_relative", track.material_speed_m_per_s);
  track.base_relative_material_speed_filtered_m_per_s =
      numbers_or("material_speed_base_relative_filtered", track.material_speed_filtered_m_per_s);
  for (const auto* series :
       {&track.s_m, &track.s_peak_m, &track.x_m, &track.y_m, &track.kappa_per_m, &track.speed_m_per_s,
        &track.speed_filtered_m_per_s, &track.base_relative_speed_m_per_s, &track.base_relative_speed_filtered_m_per_s,
        &track.base_relative_material_speed_m_per_s, &track.base_relative_material_speed_filtered_m_per_s}) {
    if (series->size() != track.t_s.size()) bend.Fail("every array must have one value per entry of t");
  }
  if (track.segment.size() != track.t_s.size()) bend.Fail("every array must have one value per entry of t");
  if (field("main_segment").IsNull()) {
    const auto reason = bend.raw().find("reason");
    track.reason = reason != bend.raw().end() && reason->is_string() ? reason->get<std::string>() : "no bend";
    return track;
  }
  track.main_segment = field("main_segment").Integer();
  track.peak_speed_m_per_s = field("peak_speed").Number();
  track.peak_time_s = field("peak_time").Number();
  track.onset_time_s = field("onset_time").Number();
  track.end_time_s = field("end_time").Number();
  return track;
}

std::vector<double> ReadTrajectoryFrames(const std::string& path,
                                         const std::function<void(ArmFrame&&, std::size_t)>& visit) {
  const JsonSource source{path, {}};
  auto numbers = [](const JsonValue& value) {
    std::vector<double> out;
    for (const JsonValue& item : value.Array()) out.push_back(item.Number());
    return out;
  };
  auto field = [&](const JsonValue& object, const char* key) {
    const auto it = object.raw().find(key);
    if (it == object.raw().end())
      JsonValue(nlohmann::json(), source, ChildPath(object.path(), key)).Fail("required field is missing");
    return JsonValue(*it, source, ChildPath(object.path(), key));
  };
  // `s` follows `frames` in the file (keys in order): the frames' arrays are
  // checked against each other as they come, and against `s` at the end.
  std::size_t nodes = 0;
  std::size_t frames = 0;
  const nlohmann::json document =
      ReadJsonFileStreaming(path, path, "frames", [&](const nlohmann::json& value, std::size_t k) {
        const JsonValue frame_value(value, source, IndexPath("frames", k));
        ArmFrame frame;
        frame.t_s = field(frame_value, "t").Number();
        frame.x_m = numbers(field(frame_value, "x"));
        frame.y_m = numbers(field(frame_value, "y"));
        frame.theta_rad = numbers(field(frame_value, "theta"));
        frame.kappa_per_m = numbers(field(frame_value, "kappa"));
        if (k == 0) nodes = frame.x_m.size();
        for (const auto* array : {&frame.x_m, &frame.y_m, &frame.theta_rad, &frame.kappa_per_m}) {
          if (array->size() != nodes) {
            frame_value.Fail("arrays must have one value per arc length of s (" + std::to_string(nodes) +
                             " in frames[0])");
          }
        }
        if (frame_value.raw().contains("u")) frame.u = numbers(field(frame_value, "u"));
        if (frame_value.raw().contains("s_bar")) {
          frame.has_target = true;
          frame.s_bar_m = field(frame_value, "s_bar").Number();
          frame.target_m = field(frame_value, "target").Vector2();
        }
        visit(std::move(frame), k);
        ++frames;
      });
  const JsonValue root(document, source, "");
  if (!document.is_object()) root.Fail("expected an object");
  field(root, "frames").Array();
  std::vector<double> s_m = numbers(field(root, "s"));
  if (frames > 0 && s_m.size() != nodes) {
    JsonValue(document.at("frames"), source, "frames")
        .Fail("arrays must have one value per arc length of s (" + std::to_string(s_m.size()) + "), got " +
              std::to_string(nodes));
  }
  return s_m;
}

ArmTrajectory LoadTrajectory(const std::string& path) {
  ArmTrajectory trajectory;
  trajectory.s_m =
      ReadTrajectoryFrames(path, [&](ArmFrame&& frame, std::size_t) { trajectory.frames.push_back(std::move(frame)); });
  return trajectory;
}

}  // namespace octoarm::io
