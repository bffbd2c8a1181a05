// Phone recordings read from files: every sample file of ../shared/data/phone-formats/ with its units, signs
// and sample counts (counts checked independently with Python's csv module), and the malformed-file suite.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>

#include "irbnav/platform/phone/phone_recording_source.hpp"

#include "CppUTest/TestHarness.h"

namespace pp = irbnav::platform::phone;
namespace pm = irbnav::drivers::phone_mems;

namespace {

std::string shared(const char* rel) { return std::string(IRBNAV_SHARED_DATA_DIR) + "/phone-formats/" + rel; }

bool present(const std::string& path, const char* test) {
  if (std::filesystem::exists(path)) return true;
  std::printf("\nSKIPPED %s: %s not found (../shared/data is absent)\n", test, path.c_str());
  return false;
}

struct Drained {
  std::size_t n = 0;
  irbnav::hal::ImuSample first{}, last{};
  irbnav::hal::Status end = irbnav::hal::Status::kOk;
};

Drained drain(pp::PhoneRecordingSource& s) {
  Drained d;
  irbnav::hal::ImuSample x;
  while ((d.end = s.poll(x)) == irbnav::hal::Status::kOk) {
    if (d.n == 0) d.first = x;
    d.last = x;
    ++d.n;
  }
  return d;
}

std::string tempFile(const char* name, const std::string& text) {
  static const std::string run = std::to_string(std::random_device{}());
  const std::string path = (std::filesystem::temp_directory_path() / ("irbnav-phone-" + run + "-" + name)).string();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  std::fputs(text.c_str(), f);
  std::fclose(f);
  return path;
}

std::string openError(const std::string& path) {
  pp::PhoneRecordingSource s;
  pp::PhoneSourceConfig c;
  c.files = {path};
  if (!s.open(c)) return s.error();
  drain(s);
  return s.error();
}

}  // namespace

TEST_GROUP(PhoneRecording){};

TEST(PhoneRecording, SensorLogMergesItsTwoClocks) {
  const std::string path = shared("sensorlog/2023-06-16_18_48_38_my_iOS_device.head201.csv");
  if (!present(path, "PhoneRecording.SensorLogMergesItsTwoClocks")) return;
  pp::PhoneRecordingSource s;
  pp::PhoneSourceConfig c;
  c.files = {path};
  CHECK_TEXT(s.open(c), s.error().c_str());
  CHECK(s.plan(0).format == pm::PhoneFormat::kSensorLog);
  const Drained d = drain(s);
  CHECK(d.end == irbnav::hal::Status::kDisconnected);
  CHECK_EQUAL(200u, s.merged().accel_in);
  CHECK_EQUAL(200u, s.merged().gyro_in);
  CHECK_EQUAL(199u, d.n);  // the first gyro reading precedes the first accelerometer reading
  CHECK_EQUAL(1u, s.merged().unmatched_gyro);
  // Second gyro reading at 2975.156772625 s since boot; first row's gyro x -0.005208610557019711 rad/s.
  CHECK_EQUAL(2'975'156'773, d.first.t_meas_us);
  // At rest, z down in CoreMotion's sign: the specific force is up, about 1 g.
  const double norm = std::sqrt(d.first.f_b_mps2[0] * d.first.f_b_mps2[0] + d.first.f_b_mps2[1] * d.first.f_b_mps2[1] +
                                d.first.f_b_mps2[2] * d.first.f_b_mps2[2]);
  DOUBLES_EQUAL(9.8, norm, 0.6);
  CHECK(d.first.f_b_mps2[2] > 9.0);
}

TEST(PhoneRecording, SensorLoggerIosFromTwoFiles) {
  const std::string a = shared("sensorlogger-ios/AccelerometerUncalibrated.head201.csv");
  const std::string g = shared("sensorlogger-ios/GyroscopeUncalibrated.head201.csv");
  if (!present(a, "PhoneRecording.SensorLoggerIosFromTwoFiles")) return;
  pp::PhoneRecordingSource s;
  pp::PhoneSourceConfig c;
  c.files = {a, g};
  CHECK_FALSE(s.open(c));  // no Metadata.csv beside them: the units of the accelerometer are ambiguous
  STRCMP_CONTAINS("give --platform ios|android", s.error().c_str());
  pp::PhoneRecordingSource ios;
  c.platform = pm::PhonePlatform::kIos;
  CHECK_TEXT(ios.open(c), ios.error().c_str());
  const Drained d = drain(ios);
  CHECK_EQUAL(200u, ios.merged().accel_in);
  CHECK_EQUAL(200u, ios.merged().gyro_in);
  CHECK_EQUAL(191u, d.n);  // gyro readings inside the accelerometer's span
  CHECK_EQUAL(9u, ios.merged().unmatched_gyro);
  CHECK(d.first.f_b_mps2[2] > 8.5);  // z ≈ -0.94 g in CoreMotion's sign → ≈ +9.2 m/s²
  CHECK_EQUAL(1'699'734'109'846'237, d.first.t_meas_us);  // the first gyro reading, ns → µs
}

TEST(PhoneRecording, AndroSensorHasOnlyItsAccelerometer) {
  const std::string path = shared("androsensor/record1.csv");
  if (!present(path, "PhoneRecording.AndroSensorHasOnlyItsAccelerometer")) return;
  pp::PhoneRecordingSource s;
  pp::PhoneSourceConfig c;
  c.files = {path};
  CHECK_TEXT(s.open(c), s.error().c_str());
  CHECK(s.plan(0).format == pm::PhoneFormat::kAndroSensor);
  CHECK_FALSE(s.plan(0).gyro.present);
  const Drained d = drain(s);
  CHECK_EQUAL(491u, s.merged().accel_in);  // every row; no gyroscope was enabled in this recording
  CHECK_EQUAL(0u, d.n);
  CHECK(d.end == irbnav::hal::Status::kDisconnected);
}

TEST(PhoneRecording, PhyphoxLinearAccelerationIsRefusedClearly) {
  const std::string path = shared("phyphox/Raw Data.head201.csv");
  if (!present(path, "PhoneRecording.PhyphoxLinearAccelerationIsRefusedClearly")) return;
  STRCMP_CONTAINS("gravity removed (linear acceleration), not a specific force", openError(path).c_str());
}

TEST(PhoneRecording, IrbnavCsvRoundTrip) {
  const std::string path = tempFile("ok.csv",
                                    "t_s,ax_mps2,ay_mps2,az_mps2,gx_radps,gy_radps,gz_radps\n"
                                    "0.00,0,0,9.8,0.1,0,0\n0.01,0,0,9.8,0.2,0,0\n\n0.02,0,0,9.8,0.3,0,0\n");
  pp::PhoneRecordingSource s;
  pp::PhoneSourceConfig c;
  c.files = {path};
  CHECK(s.open(c));
  const Drained d = drain(s);
  CHECK_EQUAL(3u, d.n);
  CHECK_EQUAL(20'000, d.last.t_meas_us);
  DOUBLES_EQUAL(0.3, d.last.omega_b_radps[0], 1e-15);
  CHECK_EQUAL(1u, s.counters().blank_lines);
  std::remove(path.c_str());
}

TEST(PhoneRecording, EachStreamsLagIsTakenOffItsOwnTimes) {
  // The accelerometer ramps 1 m/s² per 10 ms, the gyro 0.1 rad/s per 10 ms, both stamped on one row.
  std::string text = "t_s,ax_mps2,ay_mps2,az_mps2,gx_radps,gy_radps,gz_radps\n";
  for (int i = 0; i <= 20; ++i) text += std::to_string(0.01 * i) + "," + std::to_string(i) + ",0,9.8," +
                                        std::to_string(0.1 * i) + ",0,0\n";
  const std::string path = tempFile("lags.csv", text);
  pp::PhoneRecordingSource s;
  pp::PhoneSourceConfig c;
  c.files = {path};
  c.accel_lag_us = 25'000;  // readings true 25 ms before their stamps
  c.gyro_lag_us = 10'000;
  CHECK(s.open(c));
  irbnav::hal::ImuSample x;
  std::size_t n = 0;
  while (s.poll(x) == irbnav::hal::Status::kOk) {
    // The output is on the gyro's corrected times: stamped t_g = t + 10 ms, so i_g = t / 10 ms + 1; the
    // accelerometer at t was stamped t + 25 ms, so its ramp value is t / 10 ms + 2.5.
    const double i_g = static_cast<double>(x.t_meas_us) / 10'000.0 + 1.0;
    DOUBLES_EQUAL(0.1 * i_g, x.omega_b_radps[0], 1e-9);
    DOUBLES_EQUAL(i_g + 1.5, x.f_b_mps2[0], 1e-9);
    ++n;
  }
  // Gyro times -10..190 ms; the accelerometer's -25..175 ms brackets the gyro's from -10 to 170 ms: 19 samples.
  CHECK_EQUAL(19u, n);
  std::remove(path.c_str());
}

TEST(PhoneRecording, MalformedFilesGetFileLineColumnAndExpectation) {
  const char* header = "t_s,ax_mps2,ay_mps2,az_mps2,gx_radps,gy_radps,gz_radps\n";
  struct Case {
    const char* name;
    const char* body;
    const char* expect;
  } cases[] = {
      {"truncated.csv", "0.00,0,0,9.8,0.1,0,0\n0.01,0,0,9.8,0.2", ":3: column 6 'gy_radps': expected a field here"},
      {"badnumber.csv", "0.00,0,0,9.8,0.1,0,0\n0.01,0,0,9.8O,0.2,0,0\n", ":3: column 4 'az_mps2': expected a number, found '9.8O'"},
      {"unsorted.csv", "0.02,0,0,9.8,0.1,0,0\n0.01,0,0,9.8,0.2,0,0\n",
       ":3: column 1 't_s': expected a time at or after the previous row's"},
      {"badtime.csv", "0.00,0,0,9.8,0.1,0,0\n12:00,0,0,9.8,0.2,0,0\n", ":3: column 1 't_s': expected a time in seconds"},
  };
  for (const Case& k : cases) {
    const std::string path = tempFile(k.name, std::string(header) + k.body);
    const std::string err = openError(path);
    STRCMP_CONTAINS(k.expect, err.c_str());
    STRCMP_CONTAINS(path.c_str(), err.c_str());
    std::remove(path.c_str());
  }
  const std::string missing = tempFile("missing.csv", "t_s,ax_mps2,ay_mps2,gx_radps,gy_radps,gz_radps\n0,0,0,0,0,0\n");
  pp::PhoneRecordingSource s;
  pp::PhoneSourceConfig c;
  c.files = {missing};
  c.format = pm::PhoneFormat::kIrbnavCsv;
  CHECK_FALSE(s.open(c));
  STRCMP_CONTAINS(":1: irbnav header without the column 'az_mps2'", s.error().c_str());
  std::remove(missing.c_str());
  const std::string junk = tempFile("junk.csv", "hello,world\n1,2\n");
  STRCMP_CONTAINS("not a recognised phone recording (tried irbnav, androsensor, sensorlog, sensorlogger, phyphox",
                  openError(junk).c_str());
  std::remove(junk.c_str());
}

TEST(PhoneRecording, UnsortedRowsCanBeDroppedAndCountedInstead) {
  const std::string path = tempFile("unsorted_ok.csv",
                                    "t_s,ax_mps2,ay_mps2,az_mps2,gx_radps,gy_radps,gz_radps\n"
                                    "0.00,0,0,9.8,0.1,0,0\n0.02,0,0,9.8,0.1,0,0\n0.01,0,0,9.8,0.1,0,0\n0.03,0,0,9.8,0.1,0,0\n");
  pp::PhoneRecordingSource s;
  pp::PhoneSourceConfig c;
  c.files = {path};
  c.allow_unsorted = true;
  CHECK(s.open(c));
  const Drained d = drain(s);
  CHECK_EQUAL(3u, d.n);
  CHECK_EQUAL(2u, s.counters().unsorted_dropped);  // its accelerometer and its gyroscope reading
  std::remove(path.c_str());
}

#include "heap_guard.hpp"

IRBNAV_HEAP_TEST(PhoneRecording, ReadingAllocatesNothingPerRowSoLongFilesStayInBoundedMemory) {
  // 20,000 rows (200 s at 100 Hz). After the first rows have sized the line buffer, reading and merging the
  // rest allocates nothing: memory does not grow with the length of the recording.
  std::string text = "t_s,ax_mps2,ay_mps2,az_mps2,gx_radps,gy_radps,gz_radps\n";
  for (int k = 0; k < 20'000; ++k) {
    char row[96];
    std::snprintf(row, sizeof row, "%.2f,0.0123,-0.0456,9.80665,0.001,-0.002,0.003\n", 0.01 * k);
    text += row;
  }
  const std::string path = tempFile("long.csv", text);
  pp::PhoneRecordingSource s;
  pp::PhoneSourceConfig c;
  c.files = {path};
  CHECK(s.open(c));
  irbnav::hal::ImuSample x;
  for (int k = 0; k < 100; ++k) CHECK(s.poll(x) == irbnav::hal::Status::kOk);  // warm-up
  std::size_t n = 0, allocations = 0;
  {
    irbnav::test::HeapGuard guard;
    while (s.poll(x) == irbnav::hal::Status::kOk) ++n;
    guard.disarm();
    allocations = guard.allocations();
  }
  CHECK_EQUAL(20'000u - 100u, n);
  CHECK_EQUAL(0u, allocations);
  std::remove(path.c_str());
}

TEST(PhoneRecording, ConstructedSemicolonAndroSensorWithAGyroscope) {
  // Constructed (no real sample of this variant exists, SOURCE.md): AndroSensor's ';' export with the gyroscope
  // enabled; its decimal point stays a point in this variant.
  const std::string path = tempFile(
      "androsensor_semicolon.csv",
      "ACCELEROMETER X (m/s²);ACCELEROMETER Y (m/s²);ACCELEROMETER Z (m/s²);GYROSCOPE X (rad/s);GYROSCOPE Y "
      "(rad/s);GYROSCOPE Z (rad/s);Time since start in ms ;YYYY-MO-DD HH-MI-SS_SSS\n"
      "0.1;0.2;9.7;0.01;0.02;0.03;10;2022-03-16 14:07:17:870\n"
      "0.1;0.2;9.8;0.01;0.02;0.04;20;2022-03-16 14:07:17:880\n"
      "0.1;0.2;9.9;0.01;0.02;0.05;30;2022-03-16 14:07:17:890\n");
  pp::PhoneRecordingSource s;
  pp::PhoneSourceConfig c;
  c.files = {path};
  CHECK_TEXT(s.open(c), s.error().c_str());
  CHECK_EQUAL(';', s.plan(0).separator);
  CHECK(s.plan(0).gyro.present);
  const Drained d = drain(s);
  CHECK_EQUAL(3u, d.n);
  CHECK_EQUAL(10'000, d.first.t_meas_us);
  DOUBLES_EQUAL(9.9, d.last.f_b_mps2[2], 1e-12);
  DOUBLES_EQUAL(0.05, d.last.omega_b_radps[2], 1e-12);
  std::remove(path.c_str());
}

TEST(PhoneRecording, ConstructedPhyphoxTabAndSemicolonExportsWithADecimalComma) {
  // Constructed (no real sample exists, SOURCE.md): phyphox's "Tabulator" and "Semicolon, decimal comma"
  // exports of an experiment with the accelerometer (with g) and the gyroscope, quoted headers as in the
  // comma export. The three encodings of the same rows read to the same samples.
  const char* rows[][2] = {
      {"\"Time (s)\"\t\"Acceleration x (m/s^2)\"\t\"Acceleration y (m/s^2)\"\t\"Acceleration z (m/s^2)\"\t"
       "\"Gyroscope x (rad/s)\"\t\"Gyroscope y (rad/s)\"\t\"Gyroscope z (rad/s)\"\n"
       "1.0E-2\t0.125\t-0.25\t9.75\t1.5E-2\t-2.0E-3\t0.5\n"
       "2.0E-2\t0.125\t-0.25\t9.8\t1.5E-2\t-2.0E-3\t0.625\n",
       "phyphox_tab.csv"},
      {"\"Time (s)\";\"Acceleration x (m/s^2)\";\"Acceleration y (m/s^2)\";\"Acceleration z (m/s^2)\";"
       "\"Gyroscope x (rad/s)\";\"Gyroscope y (rad/s)\";\"Gyroscope z (rad/s)\"\n"
       "1,0E-2;0,125;-0,25;9,75;1,5E-2;-2,0E-3;0,5\n"
       "2,0E-2;0,125;-0,25;9,8;1,5E-2;-2,0E-3;0,625\n",
       "phyphox_semicolon.csv"},
  };
  const char separators[] = {'\t', ';'};
  for (int i = 0; i < 2; ++i) {
    const std::string path = tempFile(rows[i][1], rows[i][0]);
    pp::PhoneRecordingSource s;
    pp::PhoneSourceConfig c;
    c.files = {path};
    CHECK_TEXT(s.open(c), s.error().c_str());
    CHECK(s.plan(0).format == pm::PhoneFormat::kPhyphox);
    CHECK_EQUAL(separators[i], s.plan(0).separator);
    CHECK(s.plan(0).gyro.present);
    const Drained d = drain(s);
    CHECK_TEXT(d.end == irbnav::hal::Status::kDisconnected, s.error().c_str());
    CHECK_EQUAL(2u, d.n);
    CHECK_EQUAL(10'000, d.first.t_meas_us);
    CHECK_EQUAL(20'000, d.last.t_meas_us);
    DOUBLES_EQUAL(9.8, d.last.f_b_mps2[2], 1e-12);
    DOUBLES_EQUAL(-0.25, d.last.f_b_mps2[1], 1e-12);
    DOUBLES_EQUAL(0.625, d.last.omega_b_radps[2], 1e-12);
    DOUBLES_EQUAL(-2.0e-3, d.first.omega_b_radps[1], 1e-15);
    std::remove(path.c_str());
  }
}
