#include "irbnav/tools/nav_files.hpp"

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>

#include <fmt/format.h>

#include "irbnav/hal/plausibility.hpp"
#include "irbnav/tools/csv_reader.hpp"

namespace irbnav::tools {

namespace {

// The column names of docs/formats.md (constant arrays: nothing allocated).
constexpr std::array<std::string_view, 8> kReferenceColumns{"t_s", "e_m", "n_m", "u_m", "qw", "qx", "qy", "qz"};
constexpr std::array<std::string_view, 11> kFixColumns{"t_capture_s", "t_arrival_s", "e_m", "n_m",
                                                       "u_m",         "qw",          "qx",  "qy",
                                                       "qz",          "sigma_pos_m", "sigma_att_rad"};
constexpr std::array<std::string_view, 14> kTrajectoryColumns{
    "t_s", "e_m", "n_m", "u_m", "qw", "qx", "qy", "qz", "ve_mps", "vn_mps", "vu_mps", "fix_age_s", "r95_m", "status"};
// Before the 95 % radius.
constexpr std::array<std::string_view, 13> kTrajectoryColumnsV1{
    "t_s", "e_m", "n_m", "u_m", "qw", "qx", "qy", "qz", "ve_mps", "vn_mps", "vu_mps", "fix_age_s", "status"};

// Reads fields [first, first + n) as numbers.
template <int N>
bool numbers(CsvReader& r, std::size_t first, Eigen::Matrix<double, N, 1>& out) {
  for (int i = 0; i < N; ++i) {
    if (!r.number(first + static_cast<std::size_t>(i), out(i))) return false;
  }
  return true;
}

// A quaternion from four fields (w, x, y, z, or x, y, z, w when scalar_last): near unit norm (within
// hal::kQuatNormTolerance), normalised, so a file with 6 printed digits reads.
bool quaternion(CsvReader& r, std::size_t first, Eigen::Quaterniond& q, bool scalar_last = false) {
  Eigen::Vector4d v;
  if (!numbers<4>(r, first, v)) return false;
  if (scalar_last) v = Eigen::Vector4d(v(3), v(0), v(1), v(2));
  std::string why;
  if (!unitQuaternionAsRead(v, why)) return r.fail(first, why);
  q = Eigen::Quaterniond(v(0), v(1), v(2), v(3));
  return true;
}

std::string seconds(hal::TimeUs t_us) { return secondsText(t_us); }

std::string beyondWorkingArea() {
  return fmt::format("position beyond ±{:.0f} km of the origin (the widest working area)", hal::kMaxWorkingAreaM / 1000.0);
}
std::string beyondSpeed() { return fmt::format("velocity beyond ±{:g} m/s", hal::kMaxSpeedMps); }

}  // namespace

std::string secondsText(hal::TimeUs t_us) {
  // Exact µs: integer part and six decimals from the integer, never through a double.
  const bool neg = t_us < 0;
  const std::uint64_t a = neg ? static_cast<std::uint64_t>(-(t_us + 1)) + 1u : static_cast<std::uint64_t>(t_us);
  return fmt::format("{}{}.{:06}", neg ? "-" : "", a / 1'000'000u, a % 1'000'000u);
}

namespace {

// Each of the three axes of `v` (read from the columns from `first` on) within ±limit; false naming the column.
// `what` names the limit, formatted only for a refusal (a trajectory has a row per IMU sample).
bool withinAxes(CsvReader& r, std::size_t first, const Eigen::Vector3d& v, double limit, std::string (*what)()) {
  for (int i = 0; i < 3; ++i) {
    if (!(std::fabs(v(i)) <= limit)) return r.fail(first + static_cast<std::size_t>(i), what());
  }
  return true;
}

}  // namespace

namespace {

// One pose from the current row, checked against the poses before it.
bool readPose(CsvReader& r, bool scalar_last, const std::vector<ReferencePose>& before, ReferencePose& p) {
  Eigen::Vector3d v;
  if (!r.seconds(0, p.t_us) || !numbers<3>(r, 1, v) || !quaternion(r, 4, p.q_nb, scalar_last)) return false;
  p.p_n_m = v;
  if (!withinAxes(r, 1, v, hal::kMaxWorkingAreaM, beyondWorkingArea)) return false;
  if (!before.empty() && p.t_us <= before.back().t_us) {
    return r.fail(0, fmt::format("time does not increase ({} after {})", seconds(p.t_us), seconds(before.back().t_us)));
  }
  return true;
}

}  // namespace

bool readPoseRows(CsvReader& r, bool scalar_last, std::vector<ReferencePose>& out, std::string& error) {
  out.clear();
  while (r.next()) {
    ReferencePose p;
    if (!readPose(r, scalar_last, out, p)) break;
    out.push_back(p);
  }
  if (!r.error().empty()) {
    error = r.error();
    return false;
  }
  return true;
}

bool unitQuaternionAsRead(Eigen::Vector4d& wxyz, std::string& why) {
  double n = 0.0;
  if (!hal::isUnitQuaternion({wxyz(0), wxyz(1), wxyz(2), wxyz(3)}, &n)) {
    why = fmt::format("expected a unit quaternion (w,x,y,z) within {:g} of norm 1, found norm {:.6g}",
                      hal::kQuatNormTolerance, n);
    return false;
  }
  wxyz /= n;
  return true;
}

bool fixAsRead(hal::AbsoluteFix& f, const hal::FixLimits& limits, std::size_t& column, std::string& why) {
  if (!f.has_attitude) {
    f.q_nb = {1.0, 0.0, 0.0, 0.0};
    f.sigma_att_rad = 0.0;
  }
  const hal::FixCheck c = hal::checkFix(f, limits);
  switch (c) {
    case hal::FixCheck::kPlausible: break;
    case hal::FixCheck::kTimeOutOfRange:
      column = hal::isPlausibleTime(f.t_meas_us) ? 1 : 0;
      why = fmt::format("expected a time within ±{} s", hal::kTimeLimitUs / hal::kUsPerS);
      return false;
    case hal::FixCheck::kNonFinite:
      column = 2;
      why = "expected finite values";
      return false;
    case hal::FixCheck::kOutsideArea:
      column = 2;
      while (column < 4 && std::fabs(f.p_n_m[column - 2]) <= limits.max_position_m) ++column;
      why = fmt::format("expected a position within ±{:g} m of the origin (the working area), found {:g}",
                        limits.max_position_m, f.p_n_m[column - 2]);
      return false;
    case hal::FixCheck::kSigmaOutOfRange: {
      const bool pos = !hal::sigmaInRange(f.sigma_pos_m, limits.min_sigma_pos_m, limits.max_sigma_pos_m);
      column = pos ? 9 : 10;
      why = pos ? fmt::format("expected a position sigma of 0 (not given) or {:g}-{:g} m, found {:g}",
                              limits.min_sigma_pos_m, limits.max_sigma_pos_m, f.sigma_pos_m)
                : fmt::format("expected an attitude sigma of 0 (not given) or {:g}-{:g} rad ({:g}-{:g} deg), found {:g}",
                              limits.min_sigma_att_rad, limits.max_sigma_att_rad,
                              limits.min_sigma_att_rad / hal::kRadPerDeg, limits.max_sigma_att_rad / hal::kRadPerDeg,
                              f.sigma_att_rad);
      return false;
    }
    case hal::FixCheck::kBadQuaternion:
    case hal::FixCheck::kCount: {
      column = 5;
      Eigen::Vector4d v(f.q_nb[0], f.q_nb[1], f.q_nb[2], f.q_nb[3]);
      unitQuaternionAsRead(v, why);
      return false;
    }
  }
  if (f.has_attitude) {
    Eigen::Vector4d v(f.q_nb[0], f.q_nb[1], f.q_nb[2], f.q_nb[3]);
    unitQuaternionAsRead(v, why);
    f.q_nb = {v(0), v(1), v(2), v(3)};
  }
  return true;
}

TextWriter::~TextWriter() {
  std::string ignored;
  close(ignored);
}

bool TextWriter::open(const std::string& path, std::string& error) {
  path_ = path;
  failed_ = false;
  errno_ = 0;
  is_stdout_ = path == "-";
  f_ = is_stdout_ ? stdout : std::fopen(path.c_str(), "w");
  if (f_ == nullptr) {
    error = fmt::format("{}: cannot create the file: {}", path, std::strerror(errno));
    return false;
  }
  return true;
}

void TextWriter::line(const std::string& text) {
  if (f_ == nullptr || failed_) return;
  errno = 0;
  if (std::fwrite(text.data(), 1, text.size(), f_) != text.size() || std::fputc('\n', f_) == EOF) {
    failed_ = true;
    errno_ = errno;
  }
}

std::string TextWriter::failure() const {
  return fmt::format("{}: writing failed (disk full or output closed): {}", is_stdout_ ? "standard output" : path_,
                     errno_ != 0 ? std::strerror(errno_) : "an earlier write failed");
}

bool TextWriter::close(std::string& error) {
  if (f_ == nullptr) {
    if (failed_) error = failure();
    return !failed_;
  }
  const int err_before = std::ferror(f_);
  errno = 0;
  const int rc = is_stdout_ ? std::fflush(f_) : std::fclose(f_);
  if (rc != 0 && errno_ == 0) errno_ = errno;
  f_ = nullptr;
  if (failed_ || err_before != 0 || rc != 0) {
    failed_ = true;
    error = failure();
    return false;
  }
  return true;
}

std::FILE* reportStream(std::initializer_list<std::string_view> outputs) {
  for (std::string_view o : outputs) {
    if (o == "-") return stderr;
  }
  return stdout;
}

bool writeTextFile(const std::string& path, const std::string& text, std::string& error) {
  TextWriter w;
  if (!w.open(path, error)) return false;
  if (!text.empty()) w.line(text.back() == '\n' ? text.substr(0, text.size() - 1) : text);
  return w.close(error);
}

void writeHeader(TextWriter& w, const std::string& comment, const char* header) {
  std::size_t start = 0;
  while (start < comment.size()) {
    std::size_t end = comment.find('\n', start);
    if (end == std::string::npos) end = comment.size();
    if (end > start) w.line("# " + comment.substr(start, end - start));
    start = end + 1;
  }
  w.line(header);
}

bool readReference(const std::string& path, std::vector<ReferencePose>& out, std::string& error) {
  CsvReader r;
  out.clear();
  if (!r.open(path, kReferenceColumns)) {
    error = r.error();
    return false;
  }
  if (!readPoseRows(r, false, out, error)) return false;
  if (out.size() < 2) {
    error = fmt::format("{}: {} reference rows, need at least 2", path, out.size());
    return false;
  }
  return true;
}

bool writeReference(const std::string& path, const std::vector<ReferencePose>& poses, const std::string& comment,
                    std::string& error) {
  TextWriter w;
  if (!w.open(path, error)) return false;
  writeHeader(w, comment, "t_s,e_m,n_m,u_m,qw,qx,qy,qz");
  for (const ReferencePose& p : poses) {
    w.line(fmt::format("{},{:.6f},{:.6f},{:.6f},{:.9f},{:.9f},{:.9f},{:.9f}", seconds(p.t_us), p.p_n_m.x(),
                       p.p_n_m.y(), p.p_n_m.z(), p.q_nb.w(), p.q_nb.x(), p.q_nb.y(), p.q_nb.z()));
  }
  return w.close(error);
}

bool interpolateReference(const std::vector<ReferencePose>& ref, hal::TimeUs t_us, ReferencePose& out,
                          std::size_t* hint) {
  if (ref.size() < 2 || t_us < ref.front().t_us || t_us > ref.back().t_us) return false;
  const std::size_t last = ref.size() - 2;  // the segment index runs 0 .. size-2
  std::size_t i = hint != nullptr && *hint <= last && ref[*hint].t_us <= t_us ? *hint : 0;
  for (int steps = 0; i < last && ref[i + 1].t_us <= t_us; ++i, ++steps) {
    if (steps == 8) {
      // Far from the hint: binary search for the last row at or before t.
      std::size_t lo = i, hi = ref.size() - 1;
      while (hi - lo > 1) {
        const std::size_t mid = lo + (hi - lo) / 2;
        (ref[mid].t_us <= t_us ? lo : hi) = mid;
      }
      i = lo < last ? lo : last;
      break;
    }
  }
  if (hint != nullptr) *hint = i;
  const ReferencePose& a = ref[i];
  const ReferencePose& b = ref[i + 1];
  const double u = static_cast<double>(t_us - a.t_us) / static_cast<double>(b.t_us - a.t_us);
  out.t_us = t_us;
  out.p_n_m = a.p_n_m + u * (b.p_n_m - a.p_n_m);
  out.q_nb = a.q_nb.slerp(u, b.q_nb).normalized();
  return true;
}

bool readFixes(const std::string& path, std::vector<hal::AbsoluteFix>& out, std::string& error,
               const hal::FixLimits& limits) {
  CsvReader r;
  out.clear();
  if (!r.open(path, kFixColumns)) {
    error = r.error();
    return false;
  }
  while (r.next()) {
    hal::AbsoluteFix f;
    Eigen::Vector3d p;
    if (!r.seconds(0, f.t_meas_us) || !r.seconds(1, f.t_rx_us) || !numbers<3>(r, 2, p)) break;
    f.p_n_m = {p.x(), p.y(), p.z()};
    const int q_empty = int(r.empty(5)) + int(r.empty(6)) + int(r.empty(7)) + int(r.empty(8));
    if (q_empty != 0 && q_empty != 4) {
      r.fail(5, "expected all four quaternion fields or none (a position-only fix)");
      break;
    }
    if (q_empty == 0) {
      Eigen::Vector4d q;
      if (!numbers<4>(r, 5, q)) break;
      f.q_nb = {q(0), q(1), q(2), q(3)};
      f.has_attitude = true;
    }
    if (!r.empty(9) && !r.number(9, f.sigma_pos_m)) break;
    if (!r.empty(10) && !r.number(10, f.sigma_att_rad)) break;
    std::size_t column = 0;
    std::string why;
    if (!fixAsRead(f, limits, column, why)) {
      r.fail(column, why);
      break;
    }
    f.sequence = static_cast<std::uint32_t>(out.size());
    out.push_back(f);
  }
  if (!r.error().empty()) {
    error = r.error();
    return false;
  }
  return true;
}

std::string formatFixRow(const hal::AbsoluteFix& f, FixPrecision precision) {
  if (precision == FixPrecision::kExact) {
    // Shortest round-trip text: read back, every value is the same double.
    const std::string q = f.has_attitude ? fmt::format("{},{},{},{}", f.q_nb[0], f.q_nb[1], f.q_nb[2], f.q_nb[3])
                                         : std::string(",,,");
    return fmt::format("{},{},{},{},{},{},{},{}", seconds(f.t_meas_us), seconds(f.t_rx_us), f.p_n_m[0], f.p_n_m[1],
                       f.p_n_m[2], q, f.sigma_pos_m, f.has_attitude ? fmt::format("{}", f.sigma_att_rad) : std::string());
  }
  const std::string q = f.has_attitude ? fmt::format("{:.9f},{:.9f},{:.9f},{:.9f}", f.q_nb[0], f.q_nb[1], f.q_nb[2],
                                                     f.q_nb[3])
                                       : std::string(",,,");
  return fmt::format("{},{},{:.6f},{:.6f},{:.6f},{},{:.6g},{}", seconds(f.t_meas_us), seconds(f.t_rx_us), f.p_n_m[0],
                     f.p_n_m[1], f.p_n_m[2], q, f.sigma_pos_m,
                     f.has_attitude ? fmt::format("{:.6g}", f.sigma_att_rad) : std::string());
}

bool writeFixes(const std::string& path, const std::vector<hal::AbsoluteFix>& fixes, const std::string& comment,
                std::string& error) {
  TextWriter w;
  if (!w.open(path, error)) return false;
  writeHeader(w, comment, kFixesHeader);
  for (const hal::AbsoluteFix& f : fixes) w.line(formatFixRow(f, FixPrecision::kPrinted));
  return w.close(error);
}

bool trajectoryRowIsFinite(const TrajectoryRow& r) {
  return r.p_n_m.allFinite() && r.v_n_mps.allFinite() && r.q_nb.coeffs().allFinite() && std::isfinite(r.fix_age_s);
}

void appendFixed(std::string& out, char separator, double v, int precision) {
  out += separator;
  char buf[400];  // any finite double in fixed notation (up to 309 digits before the point)
  const std::to_chars_result res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, precision);
  if (res.ec == std::errc()) out.append(buf, res.ptr);
}

std::string formatTrajectoryRow(const TrajectoryRow& r) {
  // std::to_chars (correctly rounded, twice as fast as fmt here): one row per IMU sample is the replay's
  // heaviest output. The buffer holds any finite double in fixed notation (up to 309 digits before the point),
  // so a conversion cannot fail; a non-finite value is never written (the row is then not valid: "lost").
  const bool finite = trajectoryRowIsFinite(r);
  const bool valid = r.position_valid && finite;
  std::string out = seconds(r.t_us);
  out.reserve(176);
  const auto fixed = [&](double v, int precision) { appendFixed(out, ',', v, precision); };
  if (valid) {
    for (int i = 0; i < 3; ++i) fixed(r.p_n_m(i), 6);
    fixed(r.q_nb.w(), 9);
    for (int i = 0; i < 3; ++i) fixed(r.q_nb.vec()(i), 9);
    for (int i = 0; i < 3; ++i) fixed(r.v_n_mps(i), 6);
  } else {
    out += ",,,,,,,,,,";
  }
  if (!finite || r.fix_age_s < 0.0) {
    out += ',';
  } else {
    fixed(r.fix_age_s, 6);
  }
  if (!valid || !hal::isPlausibleRadius(r.r95_m)) {
    out += ',';
  } else {
    fixed(r.r95_m, 4);
  }
  out += ',';
  out += r.position_valid && !valid ? std::string("lost") : r.status;
  return out;
}

std::string formatImuRowExact(const hal::ImuSample& s) {
  return fmt::format("{},{},{},{},{},{},{}", seconds(s.t_meas_us), s.f_b_mps2[0], s.f_b_mps2[1], s.f_b_mps2[2],
                     s.omega_b_radps[0], s.omega_b_radps[1], s.omega_b_radps[2]);
}

std::string formatImuRow(const hal::ImuSample& s) {
  std::array<double, 3> f = s.f_b_mps2, w = s.omega_b_radps;
  if (s.kind == hal::ImuKind::kIncrement && s.dt_us > 0) {
    const double dt = hal::durationToSeconds(s.dt_us);
    for (std::size_t i = 0; i < 3; ++i) {
      f[i] = s.dv_b_mps[i] / dt;
      w[i] = s.dtheta_b_rad[i] / dt;
    }
  }
  return fmt::format("{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}", seconds(s.t_meas_us), f[0], f[1], f[2], w[0], w[1],
                     w[2]);
}

bool readTrajectory(const std::string& path, std::vector<TrajectoryRow>& out, std::string& error) {
  CsvReader r;
  out.clear();
  if (!r.open(path, kTrajectoryColumns, kTrajectoryColumnsV1)) {
    error = r.error();
    return false;
  }
  const std::size_t status_col = r.legacy() ? 12 : 13;
  while (r.next()) {
    TrajectoryRow t;
    if (!r.seconds(0, t.t_us)) break;
    t.position_valid = !r.empty(1);
    if (t.position_valid) {
      Eigen::Vector3d p, v;
      if (!numbers<3>(r, 1, p) || !quaternion(r, 4, t.q_nb) || !numbers<3>(r, 8, v) ||
          !withinAxes(r, 1, p, hal::kMaxWorkingAreaM, beyondWorkingArea) ||
          !withinAxes(r, 8, v, hal::kMaxSpeedMps, beyondSpeed)) {
        break;
      }
      t.p_n_m = p;
      t.v_n_mps = v;
    }
    if (!r.empty(11) && !r.number(11, t.fix_age_s)) break;
    if (!r.empty(11) && !(t.fix_age_s >= 0.0 && t.fix_age_s <= hal::durationToSeconds(hal::kTimeLimitUs))) {
      r.fail(11, fmt::format("expected a fix age from 0 to {:.3g} s", hal::durationToSeconds(hal::kTimeLimitUs)));
      break;
    }
    if (!r.legacy() && !r.empty(12)) {
      if (!r.number(12, t.r95_m)) break;
      if (!hal::isPlausibleRadius(t.r95_m) || !t.position_valid) {
        r.fail(12, t.position_valid ? "a radius from 0 to 1e6 m" : "no radius without a position");
        break;
      }
    }
    t.status = std::string(r.text(status_col));
    if (!out.empty() && t.t_us <= out.back().t_us) {
      r.fail(0, "time does not increase");
      break;
    }
    out.push_back(t);
  }
  if (!r.error().empty()) {
    error = r.error();
    return false;
  }
  return true;
}

}  // namespace irbnav::tools
