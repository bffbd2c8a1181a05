// The live phone link's decoder (docs/live.md): a header then rows, as they arrive; a row that does not
// read is counted by reason and skipped, and the stream goes on; a first line that is no known header is
// refused, and so is everything until a header comes.
#include "irbnav/drivers/phone_mems/phone_stream_decoder.hpp"

#include <string>

#include "CppUTest/TestHarness.h"

using irbnav::drivers::phone_mems::PhoneStreamDecoder;
using irbnav::drivers::phone_mems::StreamLine;

namespace {

std::string row(int k) {  // irbnav IMU CSV at 100 Hz: accel (0.1k, 0, 9.8), gyro (0, 0, 0.01k)
  return std::to_string(k / 100) + "." + (k % 100 < 10 ? "0" : "") + std::to_string(k % 100) + "0000," +
         std::to_string(0.1 * k) + ",0,9.8,0,0," + std::to_string(0.01 * k);
}

}  // namespace

TEST_GROUP(PhoneStreamDecoder){};

TEST(PhoneStreamDecoder, RowsBecomeSamplesAndABadRowIsSkippedNotFatal) {
  PhoneStreamDecoder d;
  CHECK(StreamLine::kBlank == d.line(""));
  CHECK(StreamLine::kHeader == d.line("t_s,ax_mps2,ay_mps2,az_mps2,gx_radps,gy_radps,gz_radps\r"));
  CHECK_TRUE(d.haveHeader());
  int rows = 0;
  for (int k = 0; k < 50; ++k) {
    if (k == 20) {
      CHECK(StreamLine::kSkipped == d.line("0.200000,abc,0,9.8,0,0,0"));  // a corrupt row
      CHECK(StreamLine::kSkipped == d.line("0.2"));                       // a cut one
      continue;
    }
    CHECK(StreamLine::kRow == d.line(row(k) + "\r"));
    ++rows;
  }
  CHECK_EQUAL(49, rows);
  irbnav::hal::ImuSample s;
  int n = 0;
  irbnav::hal::TimeUs last = -1;
  while (d.pop(s)) {
    CHECK(s.t_meas_us > last);
    last = s.t_meas_us;
    DOUBLES_EQUAL(static_cast<double>(s.t_meas_us) * 1e-5, s.f_b_mps2[0], 1e-9);  // the row's own values: 0.1 k
    DOUBLES_EQUAL(static_cast<double>(s.t_meas_us) * 1e-6, s.omega_b_radps[2], 1e-9);  // 0.01 k
    CHECK_EQUAL(9.8, s.f_b_mps2[2]);
    ++n;
  }
  CHECK(n >= 48);  // every row, but the newest may wait for its accelerometer bracket
  CHECK_EQUAL(1u, d.counters().bad_number);
  CHECK_EQUAL(1u, d.counters().too_short);
  CHECK_EQUAL(49u, d.counters().rows);
  CHECK_EQUAL(1u, d.counters().blank);
}

TEST(PhoneStreamDecoder, NoRowIsReadBeforeAHeaderOfAKnownFormat) {
  PhoneStreamDecoder d;
  CHECK(StreamLine::kBadHeader == d.line("0.01,0.1,0,9.8,0,0,0.01"));  // a row first: no header yet
  CHECK(StreamLine::kBadHeader == d.line("time,foo,bar"));
  CHECK_FALSE(d.haveHeader());
  CHECK_EQUAL(2u, d.counters().before_header);
  CHECK(StreamLine::kHeader == d.line("t_s,ax_mps2,ay_mps2,az_mps2,gx_radps,gy_radps,gz_radps"));
  CHECK(StreamLine::kRow == d.line(row(1)));
  CHECK(StreamLine::kSkipped == d.line(std::string(PhoneStreamDecoder::kMaxLineBytes + 1, '1')));
  CHECK_EQUAL(1u, d.counters().too_long);
}

TEST(PhoneStreamDecoder, EachStreamsLagIsTakenOffBeforeTheMerge) {
  PhoneStreamDecoder d;
  d.setStreamLags(30'000, 10'000);  // accelerometer readings true 30 ms before their stamps, the gyro's 10 ms
  CHECK(StreamLine::kHeader == d.line("t_s,ax_mps2,ay_mps2,az_mps2,gx_radps,gy_radps,gz_radps"));
  for (int k = 0; k < 50; ++k) CHECK(StreamLine::kRow == d.line(row(k)));
  irbnav::hal::ImuSample s;
  int n = 0;
  while (d.pop(s)) {
    // At true time t the gyro was stamped t + 10 ms (0.01 k with k = (t + 10 ms) / 10 ms), the accelerometer
    // t + 30 ms (0.1 k with k = (t + 30 ms) / 10 ms).
    const double t_s = static_cast<double>(s.t_meas_us) * 1e-6;
    DOUBLES_EQUAL(t_s + 0.01, s.omega_b_radps[2], 1e-9);
    DOUBLES_EQUAL(10.0 * (t_s + 0.03), s.f_b_mps2[0], 1e-9);
    ++n;
  }
  CHECK(n >= 45);
}
