#pragma once
// The one form of every options and parameter check, the same as a file
// field's ("scenario.json: rod.length: must be > 0, got -0.2"): a failed
// rule throws InputError "<what>: <field>: must be <rule>, got <value>", e.g.
// "tracking options: centerline.points: must be >= 2, got 1".
//
//   void SegmenterOptions::Check(const OptionsCheck& check) const {
//     check.AtLeast("min_area_px", min_area_px, 1).Within("threshold", threshold, 0, 1);
//   }
//   options.Check(OptionsCheck("tracking options").Member("segmenter"));

#include <string>
#include <string_view>

namespace octoarm {

class OptionsCheck {
 public:
  // `what` names the options in messages ("tracking options", "render").
  explicit OptionsCheck(std::string what, std::string prefix = {});

  // A check of the nested options `name`: their fields are named "name.field".
  OptionsCheck Member(std::string_view name) const;

  // Throws unless `holds`; `rule` is the requirement as read ("> 0", "in [0, 1]").
  const OptionsCheck& Require(bool holds, std::string_view field, double value, std::string_view rule) const;
  // The same for a requirement between fields: "min_step_s: must be <= initial_step_s (1), got 2".
  const OptionsCheck& Require(bool holds, std::string_view field, std::string_view value, std::string_view rule) const;

  const OptionsCheck& Positive(std::string_view field, double value) const;               // > 0
  const OptionsCheck& NonNegative(std::string_view field, double value) const;            // >= 0
  const OptionsCheck& AtLeast(std::string_view field, double value, double bound) const;  // >= bound
  const OptionsCheck& AtMost(std::string_view field, double value, double bound) const;   // <= bound
  // In the closed interval [low, high].
  const OptionsCheck& Within(std::string_view field, double value, double low, double high) const;
  // In the open interval (low, high).
  const OptionsCheck& Between(std::string_view field, double value, double low, double high) const;

 private:
  std::string what_;
  std::string prefix_;
};

// The shortest text that reads back as `value` ("0.1", "1e+308", "nan").
std::string FormatNumber(double value);

}  // namespace octoarm
