#include "core/io/calibration_io.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "tests/testing/temp_dir.h"

namespace octoarm::io {
namespace {

using octoarm::testing::TempDir;

// Two cameras as anipose writes them, in millimetres: A looks along the
// world's z from 500 mm back; B is turned 90 degrees about y (Rodrigues
// [0, pi/2, 0]: x_cam = (Z, Y, -X) + t) with a barrel lens (k1 = -0.1).
constexpr char kTwoCameras[] = R"([cam_0]
name = "A"
size = [ 640, 480,]
matrix = [ [ 600.0, 0.0, 320.0,], [ 0.0, 610.0, 240.0,], [ 0.0, 0.0, 1.0,],]
distortions = [ 0.0, 0.0, 0.0, 0.0, 0.0,]
rotation = [ 0.0, 0.0, 0.0,]
translation = [ 0.0, 0.0, 500.0,]

[cam_1]
name = "B"
size = [ 600, 400,]
matrix = [ [ 800.0, 0.0, 300.5,], [ 0.0, 800.0, 200.25,], [ 0.0, 0.0, 1.0,],]
distortions = [ -0.1, 0.0, 0.0, 0.0, 0.0,]
rotation = [ 0.0, 1.5707963267948966, 0.0,]
translation = [ 0.0, 0.0, 400.0,]

[metadata]
adjusted = false
error = 0.25
)";

// kTwoCameras with the first line that starts with `line_start` replaced by
// `replacement` (removed when empty).
std::string TwoCamerasWith(const std::string& line_start, const std::string& replacement) {
  std::string text = kTwoCameras;
  const std::size_t begin = text.find(line_start);
  const std::size_t end = text.find('\n', begin) + 1;
  text.replace(begin, end - begin, replacement.empty() ? "" : replacement + "\n");
  return text;
}

std::string ErrorOf(const std::string& path) {
  try {
    LoadCameraCalibration(path, 1000.0);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(AniposeCalibration, ReadsTheExactNumbersInMetres) {
  TempDir dir;
  const std::vector<PerspectiveCamera> cameras =
      ReadAniposeCalibration(dir.Write("calibration.toml", kTwoCameras), 1000.0);
  ASSERT_EQ(cameras.size(), 2u);
  // Every field of both cameras, the distortions included (A has none).
  const PerspectiveCamera& a = cameras[0];
  EXPECT_EQ(a.name(), "A");
  EXPECT_EQ(a.intrinsics(), (Intrinsics{600.0, 610.0, 320.0, 240.0, 640, 480}));
  EXPECT_EQ(a.distortion(), Distortion{});
  EXPECT_EQ(a.rotation(), Eigen::Matrix3d::Identity());
  EXPECT_EQ(a.translation_m(), Eigen::Vector3d(0.0, 0.0, 0.5));
  const PerspectiveCamera& b = cameras[1];
  EXPECT_EQ(b.name(), "B");
  EXPECT_EQ(b.intrinsics(), (Intrinsics{800.0, 800.0, 300.5, 200.25, 600, 400}));
  EXPECT_EQ(b.distortion(), (Distortion{-0.1, 0.0, 0.0, 0.0, 0.0}));
  EXPECT_EQ(b.translation_m(), Eigen::Vector3d(0.0, 0.0, 0.4));
  Eigen::Matrix3d turned;
  turned << 0, 0, 1, 0, 1, 0, -1, 0, 0;
  EXPECT_LT((b.rotation() - turned).norm(), 1e-15);
}

TEST(AniposeCalibration, CamerasProjectAsThePinholeFormula) {
  TempDir dir;
  const std::vector<PerspectiveCamera> cameras =
      ReadAniposeCalibration(dir.Write("calibration.toml", kTwoCameras), 1000.0);
  const Eigen::Vector3d world(0.01, -0.02, 0.03);  // m
  // A: x_cam = X + (0, 0, 0.5) = (0.01, -0.02, 0.53), no distortion.
  const Eigen::Vector2d a(600.0 * 0.01 / 0.53 + 320.0, 610.0 * -0.02 / 0.53 + 240.0);
  EXPECT_LT((cameras[0].Project(world) - a).norm(), 1e-9);
  // B: x_cam = (Z, Y, -X) + (0, 0, 0.4) = (0.03, -0.02, 0.39); radial factor 1 + k1 r^2.
  const double x = 0.03 / 0.39, y = -0.02 / 0.39;
  const double radial = 1.0 - 0.1 * (x * x + y * y);
  const Eigen::Vector2d b(800.0 * radial * x + 300.5, 800.0 * radial * y + 200.25);
  EXPECT_LT((cameras[1].Project(world) - b).norm(), 1e-9);
  // By hand: r^2 = 0.0013 / 0.1521, radial = 0.99914529914..., u = 300.5 + 61.48586456...
  EXPECT_NEAR(cameras[1].Project(world).x(), 361.98586456278764, 1e-9);
  EXPECT_NEAR(cameras[1].Project(world).y(), 159.25942362480825, 1e-9);
}

TEST(AniposeCalibration, MalformedFilesNameFileAndField) {
  struct Case {
    const char* line_start;   // of the line of kTwoCameras replaced
    const char* replacement;  // empty: the line removed
    const char* error;        // after "<path>: "
  };
  const Case cases[] = {
      {"rotation = [ 0.0, 1.57", "", "cam_1.rotation: required field is missing"},
      {"matrix = [ [ 600", "matrix = [ [ 600.0, 0.0, 320.0,], [ 0.0, 610.0, 240.0,],]",
       "cam_0.matrix: must be 3x3, got 2 rows"},
      {"distortions = [ 0.0", "distortions = [ 0.0, 0.0, 0.0, 0.0,]",
       "cam_0.distortions: must hold OpenCV's 5 pinhole coefficients [k1, k2, p1, p2, k3], got 4 coefficients"},
      {"size = [ 640", "", "cam_0.size: required field is missing"},
      {"matrix = [ [ 600", "matrix = [ [ 600.0, 0.5, 320.0,], [ 0.0, 610.0, 240.0,], [ 0, 0, 1 ]]",
       "cam_0.matrix[0][1]: must be 0 in a camera matrix [[fx, 0, cx], [0, fy, cy], [0, 0, 1]], got 0.5"},
      {"distortions = [ 0.0", "fisheye = true\ndistortions = [ 0.0, 0.0, 0.0, 0.0,]",
       "cam_0.fisheye: the fisheye lens model is not supported (pinhole cameras only)"},
      {"name = \"A\"", "name = \"A\"\nnmae = \"A\"",
       "cam_0.nmae: unknown key (known here: name, fisheye, size, matrix, distortions, rotation, translation)"},
      {"name = \"B\"", "name = \"A\"", "cam_1.name: \"A\" names another camera too"},
      {"translation = [ 0.0, 0.0, 500", "translation = [ nan, 0.0, 500.0,]",
       "cam_0.translation[0]: must be finite, got nan"},
      {"translation = [ 0.0, 0.0, 400", "translation = [ 0.0, 0.0, inf,]",
       "cam_1.translation[2]: must be finite, got inf"},
      {"matrix = [ [ 800", "matrix = [ [ \"800\", 0.0, 300.5,], [ 0.0, 800.0, 200.25,], [ 0.0, 0.0, 1.0,],]",
       "cam_1.matrix[0][0]: expected a number, got a string"},
      {"[cam_0]", "cam_9 = 4\n[cam_0]", "cam_9: expected a camera table, got a number"},
  };
  TempDir dir;
  for (const Case& c : cases) {
    const std::string path = dir.Write("calib.toml", TwoCamerasWith(c.line_start, c.replacement));
    EXPECT_EQ(ErrorOf(path), path + ": " + c.error);
  }
  const std::string path = dir.Write("calib.toml", "[cam_0\n");
  EXPECT_EQ(ErrorOf(path).rfind(path + ":1: not TOML: ", 0), 0u) << ErrorOf(path);
  const std::string metadata_only = dir.Write("metadata.toml", "[metadata]\nadjusted = false\n");
  EXPECT_EQ(ErrorOf(metadata_only), metadata_only + ": no camera tables ([cam_0], [cam_1], ...)");
}

TEST(CameraCalibration, RefusesUnitsPerMeterThatAreNotPositive) {
  TempDir dir;
  const std::string toml = dir.Write("calibration.toml", kTwoCameras);
  for (double units : {0.0, -1000.0, std::nan("")}) {
    try {
      LoadCameraCalibration(toml, units);
      ADD_FAILURE() << "units_per_meter " << units << " was accepted";
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find("units_per_meter"), std::string::npos) << error.what();
    }
  }
}

// The coefficients of `cameras` as a CSV with a header of their names, 17 significant digits.
std::string DltCsv(const std::vector<std::string>& names, const std::vector<DltCoefficients>& cameras) {
  std::ostringstream csv;
  csv << std::setprecision(17);
  for (std::size_t c = 0; c < names.size(); ++c) csv << (c ? "," : "") << names[c];
  csv << "\n";
  for (int l = 0; l < 11; ++l) {
    for (std::size_t c = 0; c < cameras.size(); ++c) csv << (c ? "," : "") << cameras[c][l];
    csv << "\n";
  }
  return csv.str();
}

class DltFile : public ::testing::Test {
 protected:
  void SetUp() override {
    cameras_ = ReadAniposeCalibration(dir_.Write("calibration.toml", kTwoCameras), 1000.0);
    for (const PerspectiveCamera& camera : cameras_) dlt_.push_back(DltFromProjection(camera.ProjectionMatrix()));
  }
  std::string Write(const std::string& text) const { return dir_.Write("dlt.csv", text); }
  TempDir dir_;
  std::vector<PerspectiveCamera> cameras_;
  std::vector<DltCoefficients> dlt_;
};

TEST_F(DltFile, RoundTripProjectsAsTheProjectionMatrix) {
  const CameraCalibration calibration = LoadCameraCalibration(Write(DltCsv({"A", "B"}, dlt_)), 1.0);
  EXPECT_TRUE(calibration.perspective.empty());
  ASSERT_EQ(calibration.dlt.size(), 2u);
  const Eigen::Vector3d world(0.01, -0.02, 0.03);
  for (std::size_t c = 0; c < 2; ++c) {
    EXPECT_EQ(calibration.dlt[c].name, cameras_[c].name());
    EXPECT_EQ(calibration.dlt[c].coefficients, dlt_[c]);
    const Eigen::Matrix<double, 3, 4> projection = cameras_[c].ProjectionMatrix();
    const Eigen::Vector3d pixel = projection * world.homogeneous();
    EXPECT_LT((ProjectDlt(calibration.dlt[c].coefficients, world) - pixel.hnormalized()).norm(), 1e-9);
  }
}

TEST_F(DltFile, MillimetreCoefficientsWithoutHeaderProjectMetres) {
  // Fitted to world points in mm: P_mm = P_m diag(1e-3, 1e-3, 1e-3, 1).
  std::vector<DltCoefficients> millimetres;
  for (const PerspectiveCamera& camera : cameras_) {
    const Eigen::Matrix<double, 3, 4> projection =
        camera.ProjectionMatrix() * Eigen::Vector4d(1e-3, 1e-3, 1e-3, 1.0).asDiagonal();
    millimetres.push_back(DltFromProjection(projection));
  }
  std::string csv = DltCsv({"A", "B"}, millimetres);
  csv.erase(0, csv.find('\n') + 1);
  const std::vector<DltCamera> read = ReadDltCoefficients(Write(csv), 1000.0);
  ASSERT_EQ(read.size(), 2u);
  EXPECT_EQ(read[0].name, "cam_0");
  EXPECT_EQ(read[1].name, "cam_1");
  const Eigen::Vector3d world(0.01, -0.02, 0.03);
  for (std::size_t c = 0; c < 2; ++c) {
    // Read in metres, the millimetre fit's coefficients are the metre fit's.
    for (std::size_t i = 0; i < dlt_[c].size(); ++i) {
      EXPECT_NEAR(read[c].coefficients[i], dlt_[c][i], 1e-12 * std::abs(dlt_[c][i]) + 1e-15) << c << ", L" << i + 1;
    }
    EXPECT_LT((ProjectDlt(read[c].coefficients, world) - ProjectDlt(dlt_[c], world)).norm(), 1e-9);
  }
}

TEST_F(DltFile, MalformedFilesNameFileLineAndColumn) {
  const std::string csv = DltCsv({"A", "B"}, dlt_);
  const std::string ten_rows = csv.substr(0, csv.rfind('\n', csv.size() - 2) + 1);
  std::string path = Write(ten_rows.substr(ten_rows.find('\n') + 1));
  EXPECT_EQ(ErrorOf(path),
            path + ": expected 11 rows of coefficients (L1 to L11), after an optional header row, got 10 rows");
  // Line 4 (L3) with its second cell replaced by `cell`, or `cell` appended.
  std::size_t line4 = 0;
  for (int i = 0; i < 3; ++i) line4 = csv.find('\n', line4) + 1;
  const std::size_t comma = csv.find(',', line4), end = csv.find('\n', line4);
  const auto with_cell = [&](const std::string& cell) { return csv.substr(0, comma + 1) + cell + csv.substr(end); };
  for (const auto& [cell, error] : std::vector<std::pair<std::string, std::string>>{
           {"abc", "column 2 (B), L3: expected a number, got 'abc'"},
           {"", "column 2 (B), L3: expected a number, got an empty cell"},
           {"inf", "column 2 (B), L3: expected a number, got 'inf'"},
           {csv.substr(comma + 1, end - comma - 1) + ",7", "expected 2 columns (as in line 1), got 3"}}) {
    path = Write(with_cell(cell));
    EXPECT_EQ(ErrorOf(path), path + ":4: " + error);
  }
  std::string empty_column;
  for (std::size_t at = 0; at < csv.size();) {
    const std::size_t end = csv.find('\n', at);
    empty_column += csv.substr(at, end - at) + (at == 0 ? ",C\n" : ",\n");
    at = end + 1;
  }
  path = Write(empty_column);
  EXPECT_EQ(ErrorOf(path), path + ": column 3 is empty");
  path = Write(DltCsv({"A", "A"}, dlt_));
  EXPECT_EQ(ErrorOf(path), path + ":1: column 2: camera name \"A\" is also column 1's");
  path = Write(DltCsv({"A", ""}, dlt_));
  EXPECT_EQ(ErrorOf(path), path + ":1: column 2: empty camera name");
  path = Write("A\n1,2\n");
  EXPECT_EQ(ErrorOf(path),
            path + ": expected 11 rows of coefficients (L1 to L11), after an optional header row, got 2 rows");
}

TEST(CameraCalibration, RefusesAnUnknownExtension) {
  TempDir dir;
  const std::string path = dir.Write("calibration.yaml", kTwoCameras);
  EXPECT_EQ(ErrorOf(path), path +
                               ": unknown calibration format '.yaml': expected .toml (anipose) or .csv (DLT "
                               "coefficients)");
}

}  // namespace
}  // namespace octoarm::io
