// The solution stream's JSON lines (solution_stream.hpp).
#include "irbnav/tools/solution_stream.hpp"

#include "irbnav/hal/plausibility.hpp"

#include <cmath>
#include <bit>
#include <cstring>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace irbnav::tools {

namespace {

namespace fl = drivers::fixlink;

fl::SolutionStatus statusCode(const std::string& s) {
  if (s == "initialising") return fl::SolutionStatus::kInitialising;
  if (s == "tracking") return fl::SolutionStatus::kTracking;
  if (s == "coasting") return fl::SolutionStatus::kCoasting;
  if (s == "lost") return fl::SolutionStatus::kLost;
  return fl::SolutionStatus::kOther;
}
const char* statusFromCode(fl::SolutionStatus c) {
  switch (c) {
    case fl::SolutionStatus::kInitialising: return "initialising";
    case fl::SolutionStatus::kTracking: return "tracking";
    case fl::SolutionStatus::kCoasting: return "coasting";
    case fl::SolutionStatus::kLost: return "lost";
    default: return "other";
  }
}

}  // namespace

double headingDeg(const Eigen::Quaterniond& q_nb) {
  const Eigen::Vector3d x_n = q_nb * Eigen::Vector3d::UnitX();  // the body x axis in ENU
  double h = std::atan2(x_n.x(), x_n.y()) * 180.0 / M_PI;       // from north, clockwise
  if (h < 0.0) h += 360.0;
  return h >= 360.0 ? h - 360.0 : h;
}

// The record's codec is the driver's (drivers/fixlink/solution_record.hpp), which the firmware shares.
void encodeSolutionBinary(const SolutionMessage& m, std::span<std::uint8_t, kSolutionBinaryBytes> out) {
  fl::SolutionRecord r;
  r.seq = m.seq;
  r.t_mono_us = m.t_mono_us;
  r.t_us = m.row.t_us;
  r.status = statusCode(m.row.status);
  r.valid = m.row.position_valid;
  r.corrected = m.corrected;
  for (int i = 0; i < 3; ++i) r.p_n_m[i] = m.row.p_n_m(i);
  for (int i = 0; i < 3; ++i) r.v_n_mps[i] = static_cast<float>(m.row.v_n_mps(i));
  const double qv[4] = {m.row.q_nb.w(), m.row.q_nb.x(), m.row.q_nb.y(), m.row.q_nb.z()};
  for (int i = 0; i < 4; ++i) r.q_nb[i] = static_cast<float>(qv[i]);
  r.fix_age_s = m.row.fix_age_s >= 0 ? static_cast<float>(m.row.fix_age_s) : -1.0f;
  r.fixes_applied = static_cast<std::uint32_t>(m.fixes_applied);
  r.fixes_rejected = static_cast<std::uint32_t>(m.fixes_rejected);
  r.r95_m = hal::isPlausibleRadius(m.row.r95_m) ? static_cast<float>(m.row.r95_m) : -1.0f;
  fl::encodeSolutionRecord(r, out);
}

bool decodeSolutionBinary(std::span<const std::uint8_t> bytes, SolutionMessage& out) {
  fl::SolutionRecord r;
  if (!fl::decodeSolutionRecord(bytes, r)) return false;
  SolutionMessage m;
  m.row.status = statusFromCode(r.status);
  m.row.position_valid = r.valid;
  m.corrected = r.corrected;
  m.seq = r.seq;
  m.t_mono_us = r.t_mono_us;
  m.row.t_us = r.t_us;
  for (int i = 0; i < 3; ++i) m.row.p_n_m(i) = r.p_n_m[i];
  for (int i = 0; i < 3; ++i) m.row.v_n_mps(i) = static_cast<double>(r.v_n_mps[i]);
  m.row.q_nb = Eigen::Quaterniond(r.q_nb[0], r.q_nb[1], r.q_nb[2], r.q_nb[3]);
  m.row.fix_age_s = r.fix_age_s >= 0.0f ? static_cast<double>(r.fix_age_s) : -1.0;
  m.fixes_applied = r.fixes_applied;
  m.fixes_rejected = r.fixes_rejected;
  if (r.r95_m >= 0.0f) m.row.r95_m = static_cast<double>(r.r95_m);
  out = m;
  return true;
}

std::string nmeaSentence(const std::string& body) {
  std::uint8_t x = 0;
  for (char c : body) x ^= static_cast<std::uint8_t>(c);
  return fmt::format("${}*{:02X}\r\n", body, x);
}

std::string formatSolutionNmea(const SolutionMessage& m, const core::GeodeticPoint& origin, double utc_s) {
  double day_s = std::fmod(utc_s, 86400.0);
  if (day_s < 0) day_s += 86400.0;
  const int hh = static_cast<int>(day_s / 3600.0);
  const int mm = static_cast<int>((day_s - hh * 3600.0) / 60.0);
  const double ss = day_s - hh * 3600.0 - mm * 60.0;
  const std::string time = fmt::format("{:02}{:02}{:05.2f}", hh, mm, ss);
  if (!m.row.position_valid) return nmeaSentence(fmt::format("GPGGA,{},,,,,0,00,,,M,,M,,", time));
  const core::GeodeticPoint g = core::enuToGeodetic(origin, m.row.p_n_m.x(), m.row.p_n_m.y(), m.row.p_n_m.z());
  const auto dm = [](double deg, int deg_digits) {
    const double a = std::fabs(deg);
    int d = static_cast<int>(a);
    double minutes = (a - d) * 60.0;
    if (minutes >= 59.999995) {  // would print as 60.00000
      minutes = 0.0;
      ++d;
    }
    return fmt::format("{:0{}}{:08.5f}", d, deg_digits, minutes);
  };
  std::string out = nmeaSentence(fmt::format("GPGGA,{},{},{},{},{},6,00,,{:.3f},M,0.0,M,,", time, dm(g.lat_deg, 2),
                                             g.lat_deg >= 0 ? "N" : "S", dm(g.lon_deg, 3), g.lon_deg >= 0 ? "E" : "W",
                                             g.h_m));
  out += nmeaSentence(fmt::format("GPHDT,{:.2f},T", headingDeg(m.row.q_nb)));
  return out;
}

std::string formatSolutionJson(const SolutionMessage& m) {
  nlohmann::json j;
  j["seq"] = m.seq;
  j["t_s"] = static_cast<double>(m.row.t_us) * 1e-6;
  j["t_mono_us"] = m.t_mono_us;
  j["status"] = m.row.status;
  j["valid"] = m.row.position_valid;
  if (m.row.position_valid) {
    const Eigen::Vector3d& p = m.row.p_n_m;
    const Eigen::Vector3d& v = m.row.v_n_mps;
    const Eigen::Quaterniond& q = m.row.q_nb;
    j["p_enu_m"] = {p.x(), p.y(), p.z()};
    j["v_enu_mps"] = {v.x(), v.y(), v.z()};
    j["q_nb"] = {q.w(), q.x(), q.y(), q.z()};
    j["yaw_deg"] = headingDeg(q);
  } else {
    j["p_enu_m"] = nullptr;
    j["v_enu_mps"] = nullptr;
    j["q_nb"] = nullptr;
    j["yaw_deg"] = nullptr;
  }
  if (m.row.fix_age_s >= 0.0) {
    j["fix_age_s"] = m.row.fix_age_s;
  } else {
    j["fix_age_s"] = nullptr;
  }
  if (m.row.position_valid && hal::isPlausibleRadius(m.row.r95_m)) {
    j["r95_m"] = m.row.r95_m;
  } else {
    j["r95_m"] = nullptr;
  }
  j["fixes_applied"] = m.fixes_applied;
  j["fixes_rejected"] = m.fixes_rejected;
  j["corrected"] = m.corrected;
  return j.dump();
}

}  // namespace irbnav::tools
