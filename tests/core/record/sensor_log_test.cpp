#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "record/lateral_axis.h"
#include "record/sensor_log.h"
#include "test_support.h"

using namespace digihead;
using digihead::test::TempDir;
using digihead::test::writeText;

namespace {
std::string errorOf(const std::filesystem::path& p, const SensorLogParams& params = {}) {
  return test::errorOf([&] { SensorLog::read(p, params); });
}
}  // namespace

TEST(SensorLog, ReadsSensorLoggerAccelerometerCsv) {
  TempDir tmp;
  // Sensor Logger's column order is z, y, x; "time" is epoch ns, seconds_elapsed wins.
  writeText(tmp / "Accelerometer.csv",
            "time,seconds_elapsed,z,y,x\n"
            "1700000000000000000,0.5,9.8,0.25,-0.5\n"
            "1700000000010000000,0.51,9.7,0.5,-0.25\n"
            "1700000000020000000,0.52,9.9,0.75,0\n");
  const SensorLog log = SensorLog::read(tmp / "Accelerometer.csv", {SensorLogLayout::SensorLogger, {}, {}});
  EXPECT_EQ(log.layout, "sensor-logger");
  EXPECT_EQ(log.timeColumn, "seconds_elapsed");
  EXPECT_EQ(log.timeUnit, "s");
  ASSERT_EQ(log.size(), 3u);
  EXPECT_EQ(log.timeS[0], 0);
  EXPECT_NEAR(log.timeS[2], 0.02, 1e-12);
  EXPECT_EQ(log.axis[0], (std::vector<double>{-0.5, -0.25, 0}));
  EXPECT_EQ(log.axis[1], (std::vector<double>{0.25, 0.5, 0.75}));
  EXPECT_EQ(log.axis[2], (std::vector<double>{9.8, 9.7, 9.9}));
  EXPECT_EQ(log.line, (std::vector<int>{2, 3, 4}));
  // Auto finds the same columns.
  EXPECT_EQ(SensorLog::read(tmp / "Accelerometer.csv").axis[0], log.axis[0]);
}

TEST(SensorLog, ReadsPhyphoxExportWithQuotedHeader) {
  TempDir tmp;
  writeText(tmp / "Raw Data.csv",
            "\xEF\xBB\xBF\"Time (s)\",\"Acceleration x (m/s^2)\",\"Acceleration y (m/s^2)\",\"Acceleration z (m/s^2)\"\r\n"
            "1.000000000E-2,1.5E-1,2.0E-1,9.81E0\r\n"
            "2.000000000E-2,1.0E-1,2.5E-1,9.80E0\r\n");
  const SensorLog log = SensorLog::read(tmp / "Raw Data.csv", {SensorLogLayout::Phyphox, {}, {}});
  EXPECT_EQ(log.timeUnit, "s");
  EXPECT_EQ(log.axisColumns[1], "Acceleration y (m/s^2)");
  EXPECT_NEAR(log.timeS[1], 0.01, 1e-12);
  EXPECT_EQ(log.axis[1][1], 0.25);
}

TEST(SensorLog, ReadsTimeXyzInMillisecondsWithoutHeaderAndGuessesTheUnit) {
  TempDir tmp;
  writeText(tmp / "log.csv", "1000;0.1;0.2;9.8\n1010;0.1;0.3;9.8\n1020;0.1;0.4;9.8\n");
  const SensorLog log = SensorLog::read(tmp / "log.csv");
  EXPECT_EQ(log.layout, "time-xyz");
  EXPECT_EQ(log.timeUnit, "ms");
  EXPECT_EQ(log.firstTimeRaw, 1000);
  EXPECT_NEAR(log.timeS[2], 0.02, 1e-12);
  // Nanoseconds at 100 Hz are told apart by their spacing too.
  writeText(tmp / "ns.csv", "t,x,y,z\n5000000000,0,0,0\n5010000000,0,0,0\n");
  EXPECT_EQ(SensorLog::read(tmp / "ns.csv").timeUnit, "ns");
  EXPECT_EQ(SensorLog::read(tmp / "ns.csv", {SensorLogLayout::Auto, SensorTimeUnit::Microseconds, {}}).timeUnit, "us");
}

TEST(SensorLog, ConvertsG) {
  TempDir tmp;
  writeText(tmp / "sensorlog.csv",
            "loggingTime(txt),accelerometerTimestamp_sinceReboot(s),accelerometerAccelerationX(G),accelerometerAccelerationY(G),"
            "accelerometerAccelerationZ(G)\n"
            "2024-05-01 10:00:00.000,100.0,0.5,0,-1\n"
            "2024-05-01 10:00:00.010,100.01,0.25,0,-1\n");
  const SensorLog log = SensorLog::read(tmp / "sensorlog.csv");
  EXPECT_EQ(log.layout, "named");
  EXPECT_TRUE(log.inG);
  EXPECT_EQ(log.axis[0][0], 0.5 * 9.80665);
  EXPECT_EQ(log.axis[2][1], -9.80665);
}

TEST(SensorLog, MalformedLogsNameTheLine) {
  TempDir tmp;
  writeText(tmp / "a.csv", "time,x,y,z\n0,1,2,3\n\n10,1,abc,3\n");
  EXPECT_EQ(errorOf(tmp / "a.csv"), (tmp / "a.csv").string() + ": line 4, column 'y': not a finite number: 'abc'");
  writeText(tmp / "b.csv", "time,x,y,z\n0,1,2,3\n10,1,2\n");
  EXPECT_EQ(errorOf(tmp / "b.csv"), (tmp / "b.csv").string() + ": line 3: has 3 fields, expected at least 4");
  writeText(tmp / "c.csv", "time,x,y,z\n0,1,2,3\n20,1,2,3\n10,1,2,3\n");
  EXPECT_EQ(errorOf(tmp / "c.csv"),
            (tmp / "c.csv").string() + ": line 4, column 'time': time goes backwards (the log must be in time order)");
  writeText(tmp / "d.csv", "time,x,y,z\n0,1,nan,3\n1,1,2,3\n");
  EXPECT_EQ(errorOf(tmp / "d.csv"), (tmp / "d.csv").string() + ": line 2, column 'y': not a finite number: 'nan'");
  writeText(tmp / "e.csv", "time,x,y,z\n0,1,2,3\n");
  EXPECT_EQ(errorOf(tmp / "e.csv"), (tmp / "e.csv").string() + ": the sensor log holds fewer than two samples");
  writeText(tmp / "f.csv", "time,a,b,c\n0,1,2,3\n1,1,2,3\n");
  EXPECT_EQ(errorOf(tmp / "f.csv", {SensorLogLayout::SensorLogger, {}, {}}),
            (tmp / "f.csv").string() +
                ": line 1: not a Sensor Logger accelerometer file: the header has no column for x y z (header: 'time,a,b,c')");
}

TEST(LateralAxis, AutoPicksTheTurningAxisNotGravityNorVibration) {
  SensorLog log;
  // 100 Hz for 20 s: z carries gravity plus bumps, x fast vibration (which the
  // one-second smoothing removes), y a slow turn of ±2 m/s².
  for (int i = 0; i < 2000; ++i) {
    const double t = i / 100.0;
    log.timeS.push_back(t);
    log.axis[0].push_back(((i % 2) ? 3.0 : -3.0));
    log.axis[1].push_back(2.0 * std::sin(2 * M_PI * t / 10.0));
    log.axis[2].push_back(9.81 + ((i % 4) < 2 ? 2.5 : -2.5));
  }
  const LateralAxis a = chooseLateralAxis(log, "auto");
  EXPECT_EQ(a.axis, 1);
  EXPECT_EQ(a.sign, 1);
  EXPECT_EQ(a.gravityAxis, 2);
  EXPECT_TRUE(a.estimated);
  EXPECT_LT(a.turnVariance[0], 0.01);
  EXPECT_NEAR(a.turnVariance[1], 2.0, 0.1);  // variance of 2·sin = 2, a little less once smoothed
  EXPECT_EQ(chooseLateralAxis(log, "-x").name(), "-x");
  EXPECT_EQ(chooseLateralAxis(log, "z").axis, 2);
  EXPECT_THROW(chooseLateralAxis(log, "w"), std::invalid_argument);
}
