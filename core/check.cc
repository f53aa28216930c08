#include "core/check.h"

#include <charconv>
#include <cmath>

#include "core/error.h"

namespace octoarm {

OptionsCheck::OptionsCheck(std::string what, std::string prefix) : what_(std::move(what)), prefix_(std::move(prefix)) {}

OptionsCheck OptionsCheck::Member(std::string_view name) const {
  return OptionsCheck(what_, prefix_ + std::string(name) + ".");
}

const OptionsCheck& OptionsCheck::Require(bool holds, std::string_view field, std::string_view value,
                                          std::string_view rule) const {
  if (!holds) {
    throw InputError(what_,
                     prefix_ + std::string(field) + ": must be " + std::string(rule) + ", got " + std::string(value));
  }
  return *this;
}

const OptionsCheck& OptionsCheck::Require(bool holds, std::string_view field, double value,
                                          std::string_view rule) const {
  if (!holds) Require(false, field, FormatNumber(value), rule);
  return *this;
}

const OptionsCheck& OptionsCheck::Positive(std::string_view field, double value) const {
  return Require(value > 0, field, value, "> 0");
}

const OptionsCheck& OptionsCheck::NonNegative(std::string_view field, double value) const {
  return Require(value >= 0, field, value, ">= 0");
}

const OptionsCheck& OptionsCheck::AtLeast(std::string_view field, double value, double bound) const {
  return Require(value >= bound, field, value, ">= " + FormatNumber(bound));
}

const OptionsCheck& OptionsCheck::AtMost(std::string_view field, double value, double bound) const {
  return Require(value <= bound, field, value, "<= " + FormatNumber(bound));
}

const OptionsCheck& OptionsCheck::Within(std::string_view field, double value, double low, double high) const {
  return Require(value >= low && value <= high, field, value,
                 "in [" + FormatNumber(low) + ", " + FormatNumber(high) + "]");
}

const OptionsCheck& OptionsCheck::Between(std::string_view field, double value, double low, double high) const {
  return Require(value > low && value < high, field, value,
                 "in (" + FormatNumber(low) + ", " + FormatNumber(high) + ")");
}

std::string FormatNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

}  // namespace octoarm
