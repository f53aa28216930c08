#pragma once
// What `octoarm compare` wrote (comparison.json) held to the truth the
// session was rendered from (truth.json): the video's compared profile
// against the truth's same quantity at the video's frame times, and the
// band's coverage of it.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/statistics.h"

namespace octoarm::testing {

inline nlohmann::json ReadJson(const std::filesystem::path& file) {
  std::ifstream in(file);
  EXPECT_TRUE(in.good()) << file;
  return nlohmann::json::parse(in);
}

// truth.json's compared quantity (the base-relative material speed at the
// bend, filtered) by time, to the microsecond.
inline std::map<long long, double> TrueProfile(const nlohmann::json& truth) {
  std::map<long long, double> profile;
  const nlohmann::json& bend = truth.at("bend");
  const nlohmann::json& speed = bend.at("material_speed_base_relative_filtered");
  for (std::size_t k = 0; k < bend.at("t").size(); ++k) {
    if (speed[k].is_number()) profile[std::llround(bend["t"][k].get<double>() * 1e6)] = speed[k].get<double>();
  }
  return profile;
}

struct AgainstTruth {
  int pairs = 0;
  double r = 0;                          // Pearson r of the video's filtered profile and the truth's at its times.
  double peak_ratio = 0;                 // the video's peak / the truth's over those times.
  int band_points = 0, band_inside = 0;  // band times in the movement, and those holding the truth.
};

// The video's profile (comparison.json `experiment`, its main segment)
// against truth.json at the same times; the band's coverage over the
// movement (onset to end).
inline AgainstTruth CompareWithTruth(const nlohmann::json& comparison, const nlohmann::json& truth) {
  const std::map<long long, double> expected = TrueProfile(truth);
  const nlohmann::json& e = comparison.at("experiment");
  AgainstTruth out;
  std::vector<double> video, truth_values;
  for (std::size_t k = 0; k < e.at("t").size(); ++k) {
    const auto it = expected.find(std::llround(e["t"][k].get<double>() * 1e6));
    if (it == expected.end()) continue;
    video.push_back(e["speed_filtered"][k].get<double>());
    truth_values.push_back(it->second);
  }
  out.pairs = static_cast<int>(video.size());
  if (out.pairs < 3) return out;
  out.r = PearsonCorrelation(video, truth_values);
  out.peak_ratio =
      *std::max_element(video.begin(), video.end()) / *std::max_element(truth_values.begin(), truth_values.end());
  const nlohmann::json& band = e.at("band");
  if (!band.is_object()) return out;
  const double onset = e.at("onset"), end = onset + e.at("duration").get<double>();
  for (std::size_t k = 0; k < band.at("t").size(); ++k) {
    const double t = band["t"][k];
    const auto it = expected.find(std::llround(t * 1e6));
    if (t < onset - 1e-9 || t > end + 1e-9 || it == expected.end()) continue;
    ++out.band_points;
    if (band["low"][k].get<double>() <= it->second && it->second <= band["high"][k].get<double>()) ++out.band_inside;
  }
  return out;
}

}  // namespace octoarm::testing
