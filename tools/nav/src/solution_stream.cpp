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

template <typename T>
void put(std::uint8_t* p, T v) {
  std::uint8_t raw[sizeof(T)];
  std::memcpy(raw, &v, sizeof(T));
  for (std::size_t i = 0; i < sizeof(T); ++i) p[i] = raw[i];  // this library's hosts are little-endian (the wire)
}
template <typename T>
T get(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}
static_assert(std::endian::native == std::endian::little, "the solution record is little-endian");

std::uint8_t statusCode(const std::string& s) {
  if (s == "initialising") return 0;
  if (s == "tracking") return 1;
  if (s == "coasting") return 2;
  if (s == "lost") return 3;
  return 255;
}
const char* statusFromCode(std::uint8_t c) {
  switch (c) {
    case 0: return "initialising";
    case 1: return "tracking";
    case 2: return "coasting";
    case 3: return "lost";
    default: return "other";
  }
}

constexpr std::uint8_t kMagic[4] = {'I', 'R', 'B', 'S'};

}  // namespace

double headingDeg(const Eigen::Quaterniond& q_nb) {
  const Eigen::Vector3d x_n = q_nb * Eigen::Vector3d::UnitX();  // the body x axis in ENU
  double h = std::atan2(x_n.x(), x_n.y()) * 180.0 / M_PI;       // from north, clockwise
  if (h < 0.0) h += 360.0;
  return h >= 360.0 ? h - 360.0 : h;
}

void encodeSolutionBinary(const SolutionMessage& m, std::span<std::uint8_t, kSolutionBinaryBytes> out) {
  std::uint8_t* p = out.data();
  std::memcpy(p, kMagic, 4);
  const bool radius = m.row.position_valid && hal::isPlausibleRadius(m.row.r95_m);
  p[4] = 2;
  p[5] = statusCode(m.row.status);
  p[6] = static_cast<std::uint8_t>((m.row.position_valid ? 1 : 0) | (m.corrected ? 2 : 0) |
                                   (m.row.fix_age_s >= 0 ? 4 : 0) | (radius ? 8 : 0));
  p[7] = 0;
  put<std::uint64_t>(p + 8, m.seq);
  put<std::int64_t>(p + 16, m.t_mono_us);
  put<std::int64_t>(p + 24, m.row.t_us);
  for (int i = 0; i < 3; ++i) put<double>(p + 32 + 8 * i, m.row.position_valid ? m.row.p_n_m(i) : 0.0);
  for (int i = 0; i < 3; ++i) put<float>(p + 56 + 4 * i, m.row.position_valid ? static_cast<float>(m.row.v_n_mps(i)) : 0.0f);
  const Eigen::Quaterniond q = m.row.position_valid ? m.row.q_nb : Eigen::Quaterniond::Identity();
  const double qv[4] = {q.w(), q.x(), q.y(), q.z()};
  for (int i = 0; i < 4; ++i) put<float>(p + 68 + 4 * i, static_cast<float>(qv[i]));
  put<float>(p + 84, m.row.fix_age_s >= 0 ? static_cast<float>(m.row.fix_age_s) : -1.0f);
  put<std::uint32_t>(p + 88, static_cast<std::uint32_t>(m.fixes_applied));
  put<std::uint32_t>(p + 92, static_cast<std::uint32_t>(m.fixes_rejected));
  put<float>(p + 96, radius ? static_cast<float>(m.row.r95_m) : -1.0f);
}

bool decodeSolutionBinary(std::span<const std::uint8_t> bytes, SolutionMessage& out) {
  const bool v1 = bytes.size() == kSolutionBinaryV1Bytes;
  if (bytes.size() != kSolutionBinaryBytes && !v1) return false;
  const std::uint8_t* p = bytes.data();
  if (std::memcmp(p, kMagic, 4) != 0 || p[4] != (v1 ? 1 : 2) || (p[6] & (v1 ? ~0x07u : ~0x0Fu)) != 0 || p[7] != 0) {
    return false;
  }
  SolutionMessage m;
  m.row.status = statusFromCode(p[5]);
  m.row.position_valid = (p[6] & 1u) != 0;
  m.corrected = (p[6] & 2u) != 0;
  m.seq = get<std::uint64_t>(p + 8);
  m.t_mono_us = get<std::int64_t>(p + 16);
  m.row.t_us = get<std::int64_t>(p + 24);
  for (int i = 0; i < 3; ++i) m.row.p_n_m(i) = get<double>(p + 32 + 8 * i);
  for (int i = 0; i < 3; ++i) m.row.v_n_mps(i) = static_cast<double>(get<float>(p + 56 + 4 * i));
  m.row.q_nb = Eigen::Quaterniond(get<float>(p + 68), get<float>(p + 72), get<float>(p + 76), get<float>(p + 80));
  m.row.fix_age_s = (p[6] & 4u) != 0 ? static_cast<double>(get<float>(p + 84)) : -1.0;
  m.fixes_applied = get<std::uint32_t>(p + 88);
  m.fixes_rejected = get<std::uint32_t>(p + 92);
  if ((p[6] & 8u) != 0) {
    const float r = get<float>(p + 96);
    if (!hal::isPlausibleRadius(static_cast<double>(r))) return false;
    m.row.r95_m = static_cast<double>(r);
  }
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
