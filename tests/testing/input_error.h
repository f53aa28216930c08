#pragma once
// The message of the InputError that `action` throws, or "" when it throws
// none: error-text tests compare it with the exact expected line.

#include <string>

#include "core/error.h"

namespace octoarm::testing {

template <typename Action>
std::string InputErrorOf(Action&& action) {
  try {
    action();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace octoarm::testing
