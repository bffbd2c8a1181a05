// Phone recording decoding (drivers/phone_mems): fields, numbers, times, format detection and units, the
// accelerometer/gyroscope merge.
#include <cmath>

#include "irbnav/drivers/phone_mems/imu_stream_merger.hpp"
#include "irbnav/drivers/phone_mems/phone_format.hpp"
#include "irbnav/drivers/phone_mems/phone_row.hpp"
#include "irbnav/drivers/phone_mems/text_fields.hpp"

#include "CppUTest/TestHarness.h"

namespace pm = irbnav::drivers::phone_mems;

TEST_GROUP(PhoneText){};

TEST(PhoneText, FieldsAreSplitWithTheAppsQuirks) {
  pm::FieldSplit s;
  pm::splitFields("\xEF\xBB\xBF\"Time (s)\",\"Gyroscope x (rad/s)\" , 3\r", ',', s);
  CHECK_EQUAL(3u, s.count);
  CHECK(s.fields[0] == "Time (s)");
  CHECK(s.fields[1] == "Gyroscope x (rad/s)");
  CHECK(s.fields[2] == "3");
  pm::splitFields("12.5   0.1\t-0.2 9.8", ' ', s);  // Tyrex: runs of blanks
  CHECK_EQUAL(4u, s.count);
  CHECK(s.fields[2] == "-0.2");
  pm::splitFields("a,,c,", ',', s);
  CHECK_EQUAL(4u, s.count);
  CHECK(s.fields[1].empty());
  CHECK(s.fields[3].empty());
}

TEST(PhoneText, NumbersAndTimes) {
  double d;
  CHECK(pm::parseDouble("-5.278937554E-2", d));
  DOUBLES_EQUAL(-0.05278937554, d, 1e-15);
  CHECK_FALSE(pm::parseDouble("NaN", d));
  CHECK_FALSE(pm::parseDouble("1.5x", d));
  CHECK_FALSE(pm::parseDouble("", d));
  std::int64_t us;
  CHECK(pm::parseSecondsToUs("2975.124371625", us));
  CHECK_EQUAL(2'975'124'372, us);  // rounded to the nearest µs, exactly, from the text
  CHECK(pm::parseSecondsToUs("1699734109.7630764", us));
  CHECK_EQUAL(1'699'734'109'763'076, us);
  CHECK(pm::parseSecondsToUs("1.531604165E-2", us));
  CHECK_EQUAL(15'316, us);
  CHECK(pm::parseSecondsToUs("-0.5", us));
  CHECK_EQUAL(-500'000, us);
  CHECK_FALSE(pm::parseSecondsToUs("12:30", us));
  CHECK_FALSE(pm::parseSecondsToUs("--99567112326622", us));  // a second sign: once an overflow (the fuzzer's)
  CHECK_FALSE(pm::parseSecondsToUs("-+5.0", us));
  CHECK_FALSE(pm::parseSecondsToUs("9000000000001", us));     // beyond 9e12 s: cannot become µs
  CHECK(pm::parseSecondsToUs("9000000000000.5", us));
}

TEST_GROUP(PhoneFormat){};

TEST(PhoneFormat, EveryAppIsDetectedFromItsHeader) {
  struct Case {
    const char* header;
    const char* file;
    pm::PhoneFormat format;
  } cases[] = {
      {"t_s,ax_mps2,ay_mps2,az_mps2,gx_radps,gy_radps,gz_radps", "", pm::PhoneFormat::kIrbnavCsv},
      {"ACCELEROMETER X (m/s²),ACCELEROMETER Y (m/s²),ACCELEROMETER Z (m/s²),Time since start in ms ,YYYY", "",
       pm::PhoneFormat::kAndroSensor},
      {"loggingTime(txt),accelerometerTimestamp_sinceReboot(s),accelerometerAccelerationX(G),"
       "accelerometerAccelerationY(G),accelerometerAccelerationZ(G)",
       "", pm::PhoneFormat::kSensorLog},
      {"time,seconds_elapsed,z,y,x", "Gyroscope.csv", pm::PhoneFormat::kSensorLogger},
      {"\"Time (s)\",\"Acceleration x (m/s^2)\",\"Acceleration y (m/s^2)\",\"Acceleration z (m/s^2)\"", "",
       pm::PhoneFormat::kPhyphox},
  };
  for (const Case& c : cases) {
    pm::PlanRequest req;
    req.file_name = c.file;
    const pm::PlanResult r = pm::planFor(c.header, req);
    CHECK_TEXT(r.status == pm::PlanStatus::kOk, c.header);
    CHECK_TEXT(r.plan.format == c.format, c.header);
  }
  const pm::PlanResult unknown = pm::planFor("foo,bar,baz", pm::PlanRequest{});
  CHECK(unknown.status == pm::PlanStatus::kUnknownFormat);
  STRCMP_CONTAINS("androsensor", unknown.tried);
  CHECK_EQUAL(';', pm::detectSeparator("a;b;c,d"));
  CHECK_EQUAL('|', pm::detectSeparator("a|b|c"));
}

TEST(PhoneFormat, UnitsAndSignsBecomeSpecificForceAndRadiansPerSecond) {
  // SensorLog: g with CoreMotion's sign (flat: -1 g on z) → +9.81 m/s² specific force.
  pm::PlanResult r = pm::planFor(
      "accelerometerTimestamp_sinceReboot(s),accelerometerAccelerationX(G),accelerometerAccelerationY(G),"
      "accelerometerAccelerationZ(G),gyroTimestamp_sinceReboot(s),gyroRotationX(rad/s),gyroRotationY(rad/s),"
      "gyroRotationZ(rad/s)",
      pm::PlanRequest{});
  CHECK(r.status == pm::PlanStatus::kOk);
  pm::RowResult row = pm::decodeRow(r.plan, "10.5,0,0,-1,10.49,0.1,0.2,0.3");
  CHECK(row.status == pm::RowStatus::kOk);
  CHECK_EQUAL(2u, row.count);
  DOUBLES_EQUAL(9.80665, row.samples[0].v[2], 1e-12);
  CHECK_EQUAL(10'500'000, row.samples[0].t_us);
  CHECK_EQUAL(10'490'000, row.samples[1].t_us);  // the gyro's own clock
  DOUBLES_EQUAL(0.3, row.samples[1].v[2], 1e-15);
  // Sensor Logger, z,y,x order, ns since the epoch; iOS uncalibrated accel in g with CoreMotion's sign.
  pm::PlanRequest ios;
  ios.file_name = "AccelerometerUncalibrated.csv";
  ios.platform = pm::PhonePlatform::kIos;
  r = pm::planFor("time,seconds_elapsed,z,y,x", ios);
  CHECK(r.status == pm::PlanStatus::kOk);
  row = pm::decodeRow(r.plan, "1699734109763076400,0.037,-0.94,-0.27,0.08");
  CHECK_EQUAL(1u, row.count);
  CHECK_EQUAL(1'699'734'109'763'076, row.samples[0].t_us);
  DOUBLES_EQUAL(-0.08 * 9.80665, row.samples[0].v[0], 1e-12);  // x is the last column
  DOUBLES_EQUAL(0.94 * 9.80665, row.samples[0].v[2], 1e-12);
  pm::PlanRequest unknown_platform;
  unknown_platform.file_name = "AccelerometerUncalibrated.csv";
  CHECK(pm::planFor("time,seconds_elapsed,z,y,x", unknown_platform).status == pm::PlanStatus::kNeedPlatform);
  // phyphox "Linear Acceleration" has gravity removed: marked linear.
  r = pm::planFor("\"Time (s)\",\"Linear Acceleration x (m/s^2)\",\"Linear Acceleration y (m/s^2)\",\"Linear "
                  "Acceleration z (m/s^2)\"",
                  pm::PlanRequest{});
  CHECK(r.plan.accel.linear);
}

TEST(PhoneFormat, BadRowsNameTheirColumnAndWhatWasExpected) {
  const pm::PlanResult r =
      pm::planFor("t_s,ax_mps2,ay_mps2,az_mps2,gx_radps,gy_radps,gz_radps", pm::PlanRequest{});
  pm::RowResult row = pm::decodeRow(r.plan, "0.01,0,0,9.8,0,zero,0");
  CHECK(row.status == pm::RowStatus::kBadNumber);
  CHECK_EQUAL(5, row.error.column);
  CHECK(row.error.found == "zero");
  row = pm::decodeRow(r.plan, "0.01,0,0,9.8,0");
  CHECK(row.status == pm::RowStatus::kTooShort);
  row = pm::decodeRow(r.plan, "noon,0,0,9.8,0,0,0");
  CHECK(row.status == pm::RowStatus::kBadTime);
  CHECK_EQUAL(0, row.error.column);
  CHECK(pm::decodeRow(r.plan, "   ").status == pm::RowStatus::kBlank);
}

TEST_GROUP(ImuStreamMerger){};

namespace {
pm::SensorSample reading(pm::PhoneSensor s, std::int64_t t_us, double v) {
  pm::SensorSample x;
  x.sensor = s;
  x.t_us = t_us;
  x.v = {v, 2 * v, 3 * v};
  return x;
}
}  // namespace

TEST(ImuStreamMerger, AccelerometerIsInterpolatedAtGyroTimes) {
  pm::ImuStreamMerger m;
  m.push(reading(pm::PhoneSensor::kAccelerometer, 0, 0.0));
  m.push(reading(pm::PhoneSensor::kGyroscope, 2'500, 7.0));
  m.push(reading(pm::PhoneSensor::kAccelerometer, 10'000, 1.0));
  m.push(reading(pm::PhoneSensor::kGyroscope, 10'000, 8.0));
  irbnav::hal::ImuSample s;
  CHECK(m.pop(s));
  CHECK_EQUAL(2'500, s.t_meas_us);
  DOUBLES_EQUAL(0.25, s.f_b_mps2[0], 1e-15);
  DOUBLES_EQUAL(0.75, s.f_b_mps2[2], 1e-15);
  DOUBLES_EQUAL(7.0, s.omega_b_radps[0], 0.0);
  CHECK(s.flags & irbnav::hal::kImuFlagInterpolated);
  CHECK(m.pop(s));
  CHECK_EQUAL(10'000, s.t_meas_us);
  DOUBLES_EQUAL(1.0, s.f_b_mps2[0], 0.0);
  CHECK_FALSE(s.flags & irbnav::hal::kImuFlagInterpolated);  // an accel reading at the gyro time exactly
  CHECK_FALSE(m.pop(s));
}

TEST(ImuStreamMerger, DuplicatesBackwardsGapsAndUnbracketedAreCounted) {
  pm::ImuStreamMerger m(100'000);
  m.push(reading(pm::PhoneSensor::kGyroscope, 0, 1.0));       // before any accel: unmatched
  m.push(reading(pm::PhoneSensor::kAccelerometer, 1'000, 1.0));
  m.push(reading(pm::PhoneSensor::kAccelerometer, 1'000, 1.0));  // duplicate
  m.push(reading(pm::PhoneSensor::kAccelerometer, 500, 1.0));    // backwards
  m.push(reading(pm::PhoneSensor::kGyroscope, 5'000, 1.0));
  m.push(reading(pm::PhoneSensor::kAccelerometer, 300'000, 1.0));  // accel gap: 5 ms gyro not interpolated
  m.push(reading(pm::PhoneSensor::kGyroscope, 301'000, 1.0));      // after the last accel: waits
  irbnav::hal::ImuSample s;
  CHECK_FALSE(m.pop(s));
  m.finish();
  CHECK_FALSE(m.pop(s));
  const pm::MergerCounters& c = m.counters();
  CHECK_EQUAL(1u, c.accel_duplicates);
  CHECK_EQUAL(1u, c.accel_backwards);
  CHECK_EQUAL(1u, c.accel_gaps);
  CHECK_EQUAL(1u, c.gyro_gaps);
  CHECK_EQUAL(3u, c.unmatched_gyro);
  CHECK_EQUAL(0u, c.imu_out);
  pm::SensorSample lin = reading(pm::PhoneSensor::kAccelerometer, 400'000, 1.0);
  lin.linear = true;
  m.push(lin);
  CHECK_EQUAL(1u, m.counters().linear_refused);
}

TEST(ImuStreamMerger, ReadingsBeyondTheRangeAreDroppedByReasonAndInterpolatedAcross) {
  pm::ImuStreamMerger m;
  m.setLimits(pm::imuLimitsOf(pm::PhoneFormat::kSensorLog));  // a phone: ±16 g and ±35 rad/s, × 1.1
  m.push(reading(pm::PhoneSensor::kAccelerometer, 0, 0.0));
  m.push(reading(pm::PhoneSensor::kAccelerometer, 5'000, 1e6));   // a spike of 1e6 m/s²
  m.push(reading(pm::PhoneSensor::kAccelerometer, 10'000, 1.0));
  m.push(reading(pm::PhoneSensor::kGyroscope, 5'000, 20.0));       // 60 rad/s on z: beyond 38.5
  m.push(reading(pm::PhoneSensor::kGyroscope, 6'000, 1.0));
  m.push(reading(pm::PhoneSensor::kGyroscope, INT64_MAX, 1.0));    // a time no clock gives
  m.push(reading(pm::PhoneSensor::kAccelerometer, 20'000, 50.0));  // 150 m/s² on z: within 172.6
  m.finish();
  irbnav::hal::ImuSample s;
  CHECK(m.pop(s));
  CHECK_EQUAL(6'000, s.t_meas_us);
  DOUBLES_EQUAL(0.6, s.f_b_mps2[0], 1e-12);  // between the readings at 0 and 10 ms, not the spike
  CHECK_FALSE(m.pop(s));
  CHECK_EQUAL(1u, m.counters().accel_beyond_range);
  CHECK_EQUAL(1u, m.counters().gyro_beyond_range);
  CHECK_EQUAL(1u, m.counters().time_out_of_range);
  DOUBLES_EQUAL(16.0 * 9.80665 * 1.1, m.limits().accel_max_mps2, 1e-9);
  DOUBLES_EQUAL(18.0 * 9.80665 * 1.1, pm::imuLimitsOf(pm::PhoneFormat::kIrbnavCsv).accel_max_mps2, 1e-9);
}

TEST(ImuStreamMerger, InterpolationErrorOnASmoothSignalIsWithinTheDocumentedBound) {
  // f(t) = 2 sin(2π·2 t): |f''| ≤ 2 (4π)² ≈ 316 m/s⁴; accel at 10 ms, gyro at 10 ms offset by 3 ms.
  pm::ImuStreamMerger m;
  const double w = 4.0 * M_PI;
  double worst = 0.0;
  for (int k = 0; k < 300; ++k) {
    pm::SensorSample a = reading(pm::PhoneSensor::kAccelerometer, 10'000 * k, 0.0);
    a.v = {2.0 * std::sin(w * 0.01 * k), 0.0, 0.0};
    m.push(a);
    m.push(reading(pm::PhoneSensor::kGyroscope, 10'000 * k + 3'000, 0.0));
    irbnav::hal::ImuSample s;
    while (m.pop(s)) worst = std::max(worst, std::fabs(s.f_b_mps2[0] - 2.0 * std::sin(w * s.t_meas_us * 1e-6)));
  }
  const double bound = 0.01 * 0.01 / 8.0 * 2.0 * w * w;  // Δt²/8 · max|f''|
  CHECK(worst > 0.0);
  CHECK(worst <= bound);
}

TEST(PhoneText, ADecimalCommaIsReadAsAPointOnlyWhenUnambiguous) {
  std::array<char, 64> buf{};
  double v = 0.0;
  CHECK(pm::parseDouble(pm::decimalCommaToPoint("9,81", buf), v));
  DOUBLES_EQUAL(9.81, v, 1e-15);
  CHECK(pm::parseDouble(pm::decimalCommaToPoint("-1,5E-2", buf), v));
  DOUBLES_EQUAL(-0.015, v, 1e-15);
  STRCMP_EQUAL("1,2,3", std::string(pm::decimalCommaToPoint("1,2,3", buf)).c_str());  // two commas: left alone
  STRCMP_EQUAL("1.5,2", std::string(pm::decimalCommaToPoint("1.5,2", buf)).c_str());  // a point too
  CHECK_FALSE(pm::parseDouble(pm::decimalCommaToPoint("1.5,2", buf), v));
  // A row of a ';' plan with decimal commas decodes; the same row under a ',' plan would not.
  pm::RowPlan p;
  p.separator = ';';
  p.accel.present = true;
  p.accel.time_col = 0;
  p.accel.time_unit = pm::TimeUnit::kSeconds;
  p.accel.cols = {1, 2, 3};
  p.accel.scale = 1.0;
  const pm::RowResult r = pm::decodeRow(p, "0,5;1,25;0;9,5");
  CHECK(r.status == pm::RowStatus::kOk);
  CHECK_EQUAL(500'000, r.samples[0].t_us);
  DOUBLES_EQUAL(9.5, r.samples[0].v[2], 1e-15);
}
