// The solution stream's JSON lines (solution_stream.hpp).
#include "irbnav/tools/solution_stream.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

namespace irbnav::tools {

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
    const Eigen::Vector3d x_n = q * Eigen::Vector3d::UnitX();  // the body x axis in ENU
    double yaw = std::atan2(x_n.x(), x_n.y()) * 180.0 / M_PI;  // from north, clockwise
    if (yaw < 0.0) yaw += 360.0;
    j["yaw_deg"] = yaw;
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
  j["fixes_applied"] = m.fixes_applied;
  j["fixes_rejected"] = m.fixes_rejected;
  j["corrected"] = m.corrected;
  return j.dump();
}

}  // namespace irbnav::tools
