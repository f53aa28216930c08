#pragma once
// Multi-camera calibration files, read into the perspective camera model
// (core/perspective_camera.h): anipose's calibration.toml and the DLT
// coefficients CSV of DLTdv and Argus (docs/formats.md, "Camera calibration
// files"). Errors are InputError naming the file and the TOML path or the
// CSV line and column.
//
// Neither format records its world unit: it is the unit the calibration
// object was measured in (anipose's board `square_length`, the DLT frame's
// point coordinates), often millimetres. Every reader takes it as
// `units_per_meter` (1000 for millimetres, 1 for metres) and returns
// cameras whose world frame is in metres.

#include <string>
#include <vector>

#include "core/perspective_camera.h"

namespace octoarm::io {

// A DLT camera and its name (the CSV's header, else "cam_0", "cam_1", ...).
struct DltCamera {
  std::string name;
  DltCoefficients coefficients;  // world in metres; pixels in the digitising tool's frame.
};

// The cameras of one calibration file: `perspective` from a .toml, `dlt`
// from a .csv (the other one empty), in the file's order.
struct CameraCalibration {
  std::vector<PerspectiveCamera> perspective;
  std::vector<DltCamera> dlt;
};

// anipose's calibration.toml: every top-level table but [metadata] is a
// camera (name, size, matrix, distortions, rotation, translation), taken in
// key order as anipose does. `distortions` must hold OpenCV's 5 pinhole
// coefficients; a fisheye camera (`fisheye = true`, 4 coefficients) is
// refused. The translation is divided by `units_per_meter`.
std::vector<PerspectiveCamera> ReadAniposeCalibration(const std::string& path, double units_per_meter);

// The DLT coefficients CSV: 11 rows (L1 to L11), one column per camera,
// optionally after a header row of camera names. The coefficients are
// rescaled so that the world is in metres; the pixel frame is left as the
// tool fitted it (DLTdv and Argus: origin at the bottom left, y up).
std::vector<DltCamera> ReadDltCoefficients(const std::string& path, double units_per_meter);

// Either reader, chosen by the extension (.toml or .csv, any case); any
// other extension is refused.
CameraCalibration LoadCameraCalibration(const std::string& path, double units_per_meter);

}  // namespace octoarm::io
