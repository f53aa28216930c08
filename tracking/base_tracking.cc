#include "tracking/base_tracking.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <system_error>

#include "core/camera.h"
#include "core/log/logging.h"
#include "core/statistics.h"

namespace octoarm::tracking {
namespace {

// The lab x axis in the image: the session's base direction, else +x of the image.
void ChooseBaseDirection(const Session& session, TrackingSummary& summary) {
  summary.base_direction_px = session.base_direction_px.value_or(Eigen::Vector2d(1, 0));
  summary.base_direction_source = session.base_direction_px ? "session" : "image +x";
}

// The base marks (likelihood at least `min_likelihood`, inside the image),
// the first base marker's in a frame, by frame index.
std::map<int, Eigen::Vector2d> BaseMarks(const MarkerTable* marks, const std::set<int>& base_markers,
                                         double min_likelihood, cv::Size image) {
  std::map<int, Eigen::Vector2d> bases;
  if (!marks) return bases;
  for (const Mark& mark : marks->marks) {
    const Eigen::Vector2d& p = mark.position_px;
    if (!base_markers.count(mark.marker) || mark.likelihood < min_likelihood) continue;
    if (!(p.x() >= -0.5 && p.y() >= -0.5 && p.x() <= image.width - 0.5 && p.y() <= image.height - 0.5)) continue;
    bases.emplace(mark.frame, p);
  }
  return bases;
}

void ToLabMetres(const Camera& camera, TrackedFrame& frame) {
  frame.centerline_m.clear();
  for (const Eigen::Vector2d& p : frame.centerline_px) frame.centerline_m.push_back(camera.LabFromPixel(p));
  for (FrameMark& mark : frame.marks) mark.position_m = camera.LabFromPixel(mark.position_px);
}

// The tracked base ends of the ok frames.
BaseTrack MeasuredBases(const Pass& pass) {
  BaseTrack track;
  for (const FrameFacts& frame : pass.facts) {
    if (frame.ok && frame.tracked_base_px) track.Add(frame.index, *frame.tracked_base_px);
  }
  return track;
}

// The overlay of pass `pass` beside the final one, renamed over it when chosen.
std::string PassOverlayPath(const std::string& overlay_path, int pass) {
  if (overlay_path.empty()) return "";
  const std::filesystem::path path(overlay_path);
  return (path.parent_path() / fmt::format("{}.pass{}{}", path.stem().string(), pass, path.extension().string()))
      .string();
}

// The chosen pass's frames as they are written: from its spool (or the
// first pass's frames kept in their place), each with its filled base (when
// the base moves: FillBases relabelled the facts) and in lab metres.
FrameSequence<TrackedFrame> FinalFrames(Pass pass, std::map<std::size_t, TrackedFrame> kept,
                                        std::map<std::size_t, std::string> jumps, bool moving, BaseTrack measured,
                                        const Camera& camera) {
  struct Final {
    std::shared_ptr<TrackedFrameSpool> spool;
    std::vector<FrameFacts> facts;
    std::map<std::size_t, TrackedFrame> kept;
    std::map<std::size_t, std::string> jumps;
    BaseTrack measured;
    bool moving;
    Camera camera;
  };
  auto final = std::make_shared<Final>(Final{std::move(pass.frames), std::move(pass.facts), std::move(kept),
                                             std::move(jumps), std::move(measured), moving, camera});
  const std::size_t size = final->spool->size();
  return FrameSequence<TrackedFrame>(size, [final](const FrameSequence<TrackedFrame>::Visit& visit) {
    final->spool->Frames().ForEach([&](std::size_t k, const TrackedFrame& spooled) {
      const auto kept = final->kept.find(k);
      TrackedFrame frame = kept != final->kept.end() ? kept->second : spooled;
      if (const auto jump = final->jumps.find(k); jump != final->jumps.end()) {
        frame.ok = false;
        frame.reason = jump->second;
      }
      if (final->moving) {
        frame.base_source = final->facts[k].base_source;
        if (frame.base_source == "filled" && !final->measured.empty()) frame.base_px = final->measured.At(frame.index);
      }
      ToLabMetres(final->camera, frame);
      visit(k, frame);
    });
  });
}

// The pass at the base marks: the base mark where the frame has one, else
// the marks' track in time (interpolated, held at the ends): a base moves
// smoothly, and the tracked base end of a thick, cut base wanders by pixels.
Pass PassAtTheBaseMarks(const std::map<int, Eigen::Vector2d>& base_marks, const std::string& overlay_path,
                        const PassRunner& run_pass, BaseDecision& decision) {
  decision.moves = true;
  decision.test = BaseEvidence::kMarks;
  BaseTrack mark_track;
  for (const auto& [index, base] : base_marks) mark_track.Add(index, base);
  return run_pass(
      [&](int index) {
        const auto it = base_marks.find(index);
        return it != base_marks.end() ? BaseSeed{it->second, false, "mark"}
                                      : BaseSeed{mark_track.At(index), false, "filled"};
      },
      overlay_path);
}

// Each pass wrote its own overlay (`overlays`, the first under the
// overlay's name): the chosen one's takes that name, the others go.
void KeepTheChosenOverlay(const std::vector<std::string>& overlays, std::size_t chosen,
                          const std::string& overlay_path) {
  if (overlay_path.empty()) return;
  std::error_code ignored;
  for (std::size_t k = 1; k < overlays.size(); ++k) {
    if (k == chosen) {
      std::filesystem::rename(overlays[k], overlay_path);
    } else {
      std::filesystem::remove(overlays[k], ignored);
    }
  }
}

// The pass at base_px and, when the base moves, every frame again from the
// bases the last pass measured, while each pass tracks more frames. Returns
// the chosen pass; `kept`: the first pass's frames in its place.
Pass PassesFromTheSessionBase(const Session& session, const TrackingOptions& options, const std::string& overlay_path,
                              const PassRunner& run_pass, BaseDecision& decision,
                              std::map<std::size_t, TrackedFrame>& kept) {
  Pass chosen = run_pass([&](int) { return BaseSeed{session.base_px, false, "session"}; }, overlay_path);
  const AxisEvidence evidence = AxisEvidenceOf(chosen);
  decision.displacement_px = evidence.displacement_px;
  decision.displacement_radii = evidence.displacement_px / std::max(1e-9, evidence.radius_px);
  const bool user = session.base != BaseMode::kAuto;
  decision.test = user ? BaseEvidence::kUser : evidence.frames > 0 ? BaseEvidence::kAxis : BaseEvidence::kNone;
  const bool track_base = session.base == BaseMode::kMoves || (!user && AxisShowsMotion(evidence));
  log::Debug("base_px lies up to {:.2f} px ({:.2f} radii) from the arm's proximal axis over {} ok frames{}",
             evidence.displacement_px, decision.displacement_radii, evidence.frames,
             evidence.lost ? "; some frames find no arm there" : "");
  std::optional<Pass> first;
  std::vector<std::string> overlays = {overlay_path};
  std::size_t chosen_overlay = 0;
  for (int pass = 2; track_base && pass <= options.base_passes; ++pass) {
    const BaseTrack measured = MeasuredBases(chosen);
    if (measured.empty()) break;
    overlays.push_back(PassOverlayPath(overlay_path, pass));
    Pass next = run_pass([&](int index) { return BaseSeed{measured.Extrapolated(index), true, ""}; }, overlays.back());
    if (pass > 2 && next.summary.ok_frames <= chosen.summary.ok_frames) break;
    if (pass == 2) first = std::move(chosen);
    chosen = std::move(next);
    chosen_overlay = overlays.size() - 1;
  }
  if (first) {
    kept = KeepFramesOfTheFirstPass(*first, chosen);
    // Under auto a moving base must track at least what the still one did.
    decision.moves = user || chosen.summary.ok_frames >= first->summary.ok_frames;
    if (!decision.moves) {
      chosen = std::move(*first);
      kept.clear();
      chosen_overlay = 0;
    }
  }
  KeepTheChosenOverlay(overlays, chosen_overlay, overlay_path);
  return chosen;
}

}  // namespace

std::string ReasonKey(const std::string& reason) {
  std::string key = reason.substr(0, reason.find_first_of(":("));
  while (!key.empty() && key.back() == ' ') key.pop_back();
  return key;
}

std::optional<Eigen::Vector2d> LineInTime(const std::vector<std::pair<int, Eigen::Vector2d>>& points, int index) {
  double st = 0, stt = 0;
  Eigen::Vector2d sp = Eigen::Vector2d::Zero(), stp = Eigen::Vector2d::Zero();
  for (const auto& [frame, position] : points) {
    const double t = frame - index;
    st += t, stt += t * t, sp += position, stp += t * position;
  }
  const double n = static_cast<double>(points.size()), denominator = n * stt - st * st;
  if (denominator == 0) return std::nullopt;
  const Eigen::Vector2d velocity = (n * stp - st * sp) / denominator;
  return Eigen::Vector2d(sp / n - velocity * (st / n));
}

Eigen::Vector2d BaseTrack::At(int index) const {
  auto after = std::lower_bound(points_.begin(), points_.end(), index,
                                [](const std::pair<int, Eigen::Vector2d>& p, int i) { return p.first < i; });
  if (after == points_.end()) return points_.back().second;
  if (after->first == index || after == points_.begin()) return after->second;
  const auto& [i1, b1] = *after;
  const auto& [i0, b0] = *(after - 1);
  const double w = static_cast<double>(index - i0) / (i1 - i0);
  return (1 - w) * b0 + w * b1;
}

Eigen::Vector2d BaseTrack::Extrapolated(int index) const {
  const bool before = index<points_.front().first, after = index> points_.back().first;
  if (!before && !after) return At(index);
  const std::size_t n = std::min<std::size_t>(5, points_.size());
  if (n < 2) return At(index);
  const auto first = before ? points_.begin() : points_.end() - n;
  return LineInTime({first, first + n}, index).value_or(At(index));
}

std::set<int> BaseMarkers(const Session& session) {
  std::set<int> ids;
  for (std::size_t id = 0; id < session.marker_arclengths_m.size(); ++id) {
    if (session.marker_arclengths_m[id] == 0.0) ids.insert(static_cast<int>(id));
  }
  return ids;
}

AxisEvidence AxisEvidenceOf(const Pass& pass) {
  AxisEvidence evidence;
  std::vector<double> offsets, radius;
  for (const FrameFacts& frame : pass.facts) {
    evidence.lost = evidence.lost || frame.arm_lost;
    if (!(frame.ok || frame.reason_key == ReasonKey(kBaseAwayReason)) || !frame.base_axis_offset_px) continue;
    offsets.push_back(*frame.base_axis_offset_px);
    radius.push_back(frame.tracked_base_radius_px);
  }
  evidence.frames = static_cast<int>(offsets.size());
  if (offsets.empty()) return evidence;
  constexpr std::size_t kRun = 5;
  for (std::size_t k = 0; k + kRun <= offsets.size(); ++k) {
    evidence.displacement_px = std::max(evidence.displacement_px,
                                        Median(std::vector<double>(offsets.begin() + k, offsets.begin() + k + kRun)));
  }
  if (offsets.size() < kRun) evidence.displacement_px = Median(offsets);
  evidence.radius_px = Median(radius);
  return evidence;
}

bool AxisShowsMotion(const AxisEvidence& evidence) {
  if (evidence.frames == 0) return evidence.lost;
  return evidence.displacement_px > evidence.radius_px;
}

BaseTrack FillBases(std::vector<FrameFacts>& facts) {
  BaseTrack measured;
  for (FrameFacts& frame : facts) {
    if (frame.base_source == "tracked" && !frame.ok) frame.base_source = "filled";
    if (frame.base_source == "mark" || frame.base_source == "tracked" || frame.base_source == "session") {
      measured.Add(frame.index, frame.base_px);
    }
  }
  return measured;
}

std::map<std::size_t, TrackedFrame> KeepFramesOfTheFirstPass(const Pass& first, Pass& later) {
  std::map<std::size_t, TrackedFrame> kept;
  if (first.facts.size() != later.facts.size()) return kept;
  std::set<std::size_t> positions;
  for (std::size_t k = 0; k < first.facts.size(); ++k) {
    const FrameFacts& a = first.facts[k];
    if (later.facts[k].ok || !a.ok || !a.base_axis_offset_px) continue;
    if (*a.base_axis_offset_px <= a.tracked_base_radius_px) positions.insert(k);
  }
  if (positions.empty()) return kept;
  first.frames->Frames().ForEach([&](std::size_t k, const TrackedFrame& frame) {
    if (positions.count(k)) kept.emplace(k, frame);
  });
  TrackingSummary& summary = later.summary;
  for (std::size_t k : positions) {
    FrameFacts& replaced = later.facts[k];
    if (--summary.reasons[replaced.reason_key] == 0) summary.reasons.erase(replaced.reason_key);
    if (replaced.decode_error) --summary.decode_errors;
    replaced = first.facts[k];
    ++summary.ok_frames;
    if (replaced.tip_cut) ++summary.tips_cut;
  }
  return kept;
}

std::map<std::size_t, std::string> BaseJumps(const std::vector<FrameFacts>& facts) {
  constexpr int kSide = 3;
  std::vector<std::size_t> positions;
  for (std::size_t k = 0; k < facts.size(); ++k) {
    if (facts[k].ok && facts[k].base_source == "tracked") positions.push_back(k);
  }
  const int n = static_cast<int>(positions.size());
  std::vector<std::pair<std::size_t, double>> distances;
  for (int m = kSide; m + kSide < n; ++m) {
    std::vector<std::pair<int, Eigen::Vector2d>> around;
    for (int j = m - kSide; j <= m + kSide; ++j) {
      if (j != m) around.emplace_back(facts[positions[j]].index, facts[positions[j]].base_px);
    }
    const FrameFacts& frame = facts[positions[m]];
    distances.emplace_back(positions[m], (frame.base_px - *LineInTime(around, frame.index)).norm());
  }
  std::map<std::size_t, std::string> jumps;
  if (distances.empty()) return jumps;
  std::vector<double> values;
  for (const auto& [position, distance] : distances) values.push_back(distance);
  const double scatter = Median(values) / 1.1774;
  const double limit = std::max(1.0, 6 * scatter);
  for (const auto& [position, distance] : distances) {
    if (distance > limit) {
      jumps.emplace(position, fmt::format("{}: {:.1f} px from the line through the {} frames around (limit {:.1f} px, "
                                          "6 times their scatter)",
                                          kBaseJumpReason, distance, 2 * kSide, limit));
    }
  }
  return jumps;
}

void MarkBaseJumps(const std::map<std::size_t, std::string>& jumps, Pass& pass) {
  for (const auto& [position, reason] : jumps) {
    FrameFacts& frame = pass.facts[position];
    frame.ok = false;
    frame.reason_key = ReasonKey(reason);
    --pass.summary.ok_frames;
    ++pass.summary.reasons[frame.reason_key];
    if (frame.tip_cut) --pass.summary.tips_cut;
  }
}

TrackedVideo TrackBase(const Session& session, const MarkerTable* marks, const std::set<int>& base_markers,
                       const TrackingOptions& options, cv::Size image, const std::string& overlay_path,
                       const PassRunner& run_pass) {
  BaseDecision decision;
  decision.mode = session.base;
  std::map<std::size_t, TrackedFrame> kept;
  const std::map<int, Eigen::Vector2d> base_marks =
      BaseMarks(marks, base_markers, options.centerline.min_mark_likelihood, image);
  Pass chosen = !base_marks.empty() && session.base != BaseMode::kFixed
                    ? PassAtTheBaseMarks(base_marks, overlay_path, run_pass, decision)
                    : PassesFromTheSessionBase(session, options, overlay_path, run_pass, decision, kept);
  const bool moving = decision.moves;
  std::map<std::size_t, std::string> jumps;
  BaseTrack measured;
  if (moving) {
    jumps = BaseJumps(chosen.facts);
    MarkBaseJumps(jumps, chosen);
    measured = FillBases(chosen.facts);
  }
  TrackedVideo result;
  result.summary = std::move(chosen.summary);
  TrackingSummary& summary = result.summary;
  summary.base_moves = moving;
  summary.base_decision = decision;
  for (const FrameFacts& frame : chosen.facts) ++summary.base_sources[frame.base_source];
  ChooseBaseDirection(session, summary);
  result.frames = FinalFrames(std::move(chosen), std::move(kept), std::move(jumps), moving, std::move(measured),
                              Camera(session.meters_per_pixel, session.base_px, summary.base_direction_px));
  return result;
}

}  // namespace octoarm::tracking
