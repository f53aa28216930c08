#pragma once
// The memory a run may plan for, and the plausible ranges of the sizes and
// scales a user gives. Every size a user controls (elements, output frames,
// video frames and image size, marks, sweep and fit sizes) is checked against
// the memory it implies before anything is allocated, so an impossible
// request is one line naming the field, never a bad_alloc after minutes.

#include <optional>
#include <string>
#include <string_view>

namespace octoarm {

// 8 GiB or half the machine's physical memory, whichever is less.
double MemoryLimitBytes();

// Empty when `bytes` fit in MemoryLimitBytes(); else "<what> need about X
// GiB, more than the Y GiB allowed" (MiB below 1 GiB), then ": <hint>" when
// a hint is given.
std::optional<std::string> MemoryExcess(double bytes, std::string_view what, std::string_view hint = {});

// Plausible ranges: beyond them a value is a typing slip (an exponent too
// many), not an experiment, and would fail far later in some other stage.
inline constexpr double kMaxFps = 1e6;              // frames per second: the fastest scientific cameras.
inline constexpr double kMaxMetersPerPixel = 1.0;   // a pixel wider than a metre films no arm.
inline constexpr int kMaxMarkers = 1000;            // marker ids per frame.
inline constexpr int kMaxFrameIndex = 100'000'000;  // frame numbers of a marker file.

}  // namespace octoarm
