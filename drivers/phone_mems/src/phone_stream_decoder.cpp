// A phone app's live text stream, line by line (phone_stream_decoder.hpp).
#include "irbnav/drivers/phone_mems/phone_stream_decoder.hpp"

namespace irbnav::drivers::phone_mems {

StreamLine PhoneStreamDecoder::line(std::string_view text) {
  ++counters_.lines;
  if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
  if (text.size() > kMaxLineBytes) {
    ++counters_.too_long;
    return StreamLine::kSkipped;
  }
  if (!have_plan_) {
    if (text.find_first_not_of(" \t") == std::string_view::npos) {
      ++counters_.blank;
      return StreamLine::kBlank;
    }
    const PlanResult p = planFor(text, request_);
    plan_status_ = p.status;
    if (p.status != PlanStatus::kOk) {
      ++counters_.before_header;
      return StreamLine::kBadHeader;
    }
    plan_ = p.plan;
    have_plan_ = true;
    merger_.setLimits(imuLimitsOf(plan_.format, range_margin_));
    return StreamLine::kHeader;
  }
  const RowResult r = decodeRow(plan_, text);
  switch (r.status) {
    case RowStatus::kBlank: ++counters_.blank; return StreamLine::kBlank;
    case RowStatus::kTooShort: ++counters_.too_short; return StreamLine::kSkipped;
    case RowStatus::kBadNumber: ++counters_.bad_number; return StreamLine::kSkipped;
    case RowStatus::kBadTime: ++counters_.bad_time; return StreamLine::kSkipped;
    case RowStatus::kOk: break;
  }
  ++counters_.rows;
  counters_.no_value += r.no_value;
  for (std::size_t i = 0; i < r.count; ++i) {
    SensorSample s = r.samples[i];
    s.t_us -= s.sensor == PhoneSensor::kAccelerometer ? accel_lag_us_ : gyro_lag_us_;
    merger_.push(s);
  }
  return StreamLine::kRow;
}

}  // namespace irbnav::drivers::phone_mems
