#include "drive/camera_geometry.h"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "test_support.h"

namespace digihead {
namespace {

CameraGeometry geometry(int w, int h, double horizon, double centre, HorizonSource s = HorizonSource::Estimated) {
  return {{w, h}, horizon, centre, s};
}

TEST(CameraGeometry, FrameCentreIsTheMiddlePixel) {
  const CameraGeometry g = CameraGeometry::frameCentre({480, 360});
  EXPECT_EQ(g.horizonRow, 179.5);
  EXPECT_EQ(g.centreColumn, 239.5);
  EXPECT_EQ(g.source, HorizonSource::FrameCentre);
}

// A 480×360 reference with its horizon at row 171, and the same camera
// scaled by 4/3 with the top 48 rows cut: 640×432, horizon 4/3·171 − 48 = 180.
TEST(FrameAlignment, MapsTheSecondCameraOntoTheReference) {
  const FrameAlignment a(geometry(480, 360, 171, 240), geometry(640, 432, 180, 320));
  EXPECT_FALSE(a.identity());
  EXPECT_DOUBLE_EQ(a.scale(), 4.0 / 3.0);
  EXPECT_DOUBLE_EQ(a.toReference({320, 180}).x, 240);
  EXPECT_DOUBLE_EQ(a.toReference({320, 180}).y, 171);
  EXPECT_NEAR(a.toReference({0, 0}).x, 0, 1e-12);
  EXPECT_NEAR(a.toReference({0, 0}).y, 36, 1e-12);  // the copy's top row is the reference's row 36
  EXPECT_NEAR(a.toReference({640, 432}).y, 360, 1e-12);
  EXPECT_NEAR(a.toDrive({0, 0}).y, -48, 1e-12);      // the reference's top row was cut from the copy
  EXPECT_NEAR(a.toDrive({480, 360}).x, 640, 1e-12);
  const cv::Point2d back = a.toDrive(a.toReference({123.25, 77.5}));
  EXPECT_NEAR(back.x, 123.25, 1e-12);
  EXPECT_NEAR(back.y, 77.5, 1e-12);
}

TEST(FrameAlignment, OneGeometryIsTheIdentityAndSharesThePixels) {
  const CameraGeometry g = geometry(64, 48, 20, 31.5);
  const FrameAlignment a(g, g);
  EXPECT_TRUE(a.identity());
  const cv::Mat m(48, 64, CV_8UC1, cv::Scalar(7));
  EXPECT_EQ(a.frameToReference(m).data, m.data);
  EXPECT_EQ(a.toDriveFrame(m, cv::INTER_NEAREST, 0).data, m.data);
}

// Drive 64×48 at twice the reference's 32×24 scale: drive row y = 0.25 + 2·y_r.
TEST(FrameAlignment, ResamplesFramesBilinearlyAndMasksByNearestNeighbour) {
  const FrameAlignment a(geometry(32, 24, 0, 0), geometry(64, 48, 0.25, 0.25));
  cv::Mat rows(48, 64, CV_8UC1);
  for (int y = 0; y < 48; ++y) rows.row(y).setTo(4 * y);
  const cv::Mat frame = a.frameToReference(rows);
  ASSERT_EQ(frame.size(), cv::Size(32, 24));
  for (int y = 0; y < 23; ++y) EXPECT_EQ(frame.at<unsigned char>(y, 5), 8 * y + 1) << "row " << y;  // ¾ of row 2y, ¼ of 2y + 1
  const cv::Mat mask = a.maskToReference(rows);
  for (int y = 0; y < 24; ++y) EXPECT_EQ(mask.at<unsigned char>(y, 5), 8 * y) << "row " << y;
  EXPECT_EQ(cv::countNonZero(a.referenceCoverage()), 32 * 24);
}

TEST(FrameAlignment, DrivePixelsOutsideTheReferenceGetNoValue) {
  // The reference frame covers the drive's upper half only: drive rows 0–23 map to reference rows 0–11.
  const FrameAlignment a(geometry(32, 12, 0, 0), geometry(64, 48, 0.25, 0.25));
  const cv::Mat safe(12, 32, CV_8UC1, cv::Scalar(1));
  const cv::Mat back = a.toDriveFrame(safe, cv::INTER_NEAREST, 0);
  ASSERT_EQ(back.size(), cv::Size(64, 48));
  EXPECT_EQ(cv::countNonZero(back.rowRange(0, 24)), 24 * 64);
  EXPECT_EQ(cv::countNonZero(back.rowRange(24, 48)), 0);
  // And the other way: reference pixels below the drive's frame are not covered.
  const FrameAlignment up(geometry(64, 48, 0.25, 0.25), geometry(32, 12, 0, 0));
  const cv::Mat covered = up.referenceCoverage();
  EXPECT_EQ(cv::countNonZero(covered.rowRange(0, 24)), 24 * 64);
  EXPECT_EQ(cv::countNonZero(covered.rowRange(24, 48)), 0);
}

TEST(FrameAlignment, OnlyAnotherSizeOrAGivenHorizonIsAligned) {
  const CameraGeometry ref = geometry(480, 360, 171, 240);
  EXPECT_FALSE(needsAlignment(ref, geometry(480, 360, 175, 236)));  // two estimates of one camera
  EXPECT_TRUE(needsAlignment(ref, geometry(480, 360, 150, 240, HorizonSource::DriveJson)));
  EXPECT_FALSE(needsAlignment(ref, geometry(480, 360, 171, 240, HorizonSource::DriveJson)));
  EXPECT_TRUE(needsAlignment(ref, geometry(640, 432, 180, 320)));
}

TEST(CameraGeometry, SidecarRoundTripsAndABadOneNamesItsFile) {
  test::TempDir dir;
  const auto grids = dir / "grids.pgrid";
  EXPECT_FALSE(loadGeometrySidecar(grids));
  const CameraGeometry g = geometry(640, 432, 180.25, 319.5);
  saveGeometrySidecar(grids, g);
  EXPECT_EQ(geometrySidecarPath(grids), dir / "grids.pgrid.geometry.json");
  EXPECT_EQ(loadGeometrySidecar(grids), g);
  test::writeText(geometrySidecarPath(grids),
                  R"({"format": "digihead-camera-geometry", "version": 1, "width": 640, "height": 432, "centre_column": 3})");
  try {
    loadGeometrySidecar(grids);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), geometrySidecarPath(grids).string());
    EXPECT_EQ(e.where(), "key 'horizon_row'");
  }
}

}  // namespace
}  // namespace digihead
