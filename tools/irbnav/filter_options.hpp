#pragma once
// The error-state filter's options, shared by `replay` and `table` (core/error_state_filter.hpp,
// docs/eskf.md): the sensor model behind the process noise, its inflation, and the innovation gate.
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "finite_range.hpp"
#include "irbnav/core/filter_navigator.hpp"
#include "irbnav/core/sensor_error_model.hpp"

namespace irbnav::tools {

struct FilterOptions {
  std::string noise = "phone";  ///< phone (the filter's defaults) or a simulated sensor grade
  double noise_scale = 1.0;
  double gate_chi2 = 100.0;
  double attitude_floor_deg = 1.0;
  double accel_noise = 0.0;  ///< > 0: overrides the model's velocity random walk, m/s/√s
  double gyro_noise = 0.0;   ///< > 0: overrides the model's angle random walk, rad/√s
  double ped_vertical_sigma = 0.1;
  double ped_speed_sigma = 0.4;
  double ped_learning_max_sigma = core::PedestrianConfig{}.speed_learning_max_sigma_mps;  ///< m/s
  double ped_max_gyro_rms = 1.6;  ///< rad/s; 0 keeps the constraints on whatever the phone does
  double ped_noise_inflation = 1.4;
  double ped_gyro_inflation = core::PedestrianConfig{}.gyro_noise_inflation;
  double ped_standstill_std = 0.3;  ///< m/s²; 0: no standstill detection
  double ped_standstill_sigma = 0.2;
  double ped_speed_window = hal::durationToSeconds(core::PedestrianConfig{}.speed_window_us);  ///< s; 0: instantaneous
  double ped_direction_sigma = 0.6;  ///< m/s; 0: the walking direction is not constrained
  double huber_k = 2.0;           ///< 0: fixes fused in full within the gate
  double radius_scale = core::FilterConfig{}.radius_scale;  ///< The reported radius over the learnt one
  int radius_learning = core::FilterConfig{}.radius_learning_fixes;  ///< 0: the scale is not learnt
  int fix_noise_learning = core::FilterConfig{}.fix_noise_learning_fixes;  ///< 0: the stated sigma as given
  /// The constraints by carrying mode (steady, at the ear, swinging): "" or "KEY=VALUE,..." (parseModeConstraints).
  std::array<std::string, 3> ped_by_mode = defaultModeTexts();
  /// The fixes' reference point from the IMU in the body frame, m (empty: zero; FilterConfig::fix_lever_arm_b_m).
  std::vector<double> lever_arm_m;

  static std::array<std::string, 3> defaultModeTexts();
};

/// The carrying modes' option names, in by_mode's order (core/aid_sources.hpp, modeIndex).
inline constexpr std::array<const char*, 3> kModeOptionNames = {"--ped-steady", "--ped-at-ear", "--ped-swinging"};

/// Parses "standstill-std=V,speed-sigma=V,direction-sigma=V" (any subset, each V 0 or in 0.001..10; 0 turns
/// the source off in the mode) into m; "" sets nothing. False with a message naming the item at fault.
inline bool parseModeConstraints(const std::string& text, core::ModeConstraints& m, std::string& err) {
  m = core::ModeConstraints{};
  std::size_t at = 0;
  while (at < text.size()) {
    std::size_t end = text.find(',', at);
    if (end == std::string::npos) end = text.size();
    const std::string item = text.substr(at, end - at);
    at = end + 1;
    const std::size_t eq = item.find('=');
    const std::string key = item.substr(0, eq);
    float* field = key == "standstill-std"    ? &m.standstill_accel_std_mps2
                   : key == "speed-sigma"     ? &m.speed_sigma_mps
                   : key == "direction-sigma" ? &m.direction_sigma_mps
                                              : nullptr;
    if (field == nullptr || eq == std::string::npos) {
      err = "'" + item + "': expected standstill-std=V, speed-sigma=V or direction-sigma=V";
      return false;
    }
    const std::string value = item.substr(eq + 1);
    char* stop = nullptr;
    const double v = std::strtod(value.c_str(), &stop);
    // The base options' range (a sigma below 1 mm/s would pin the velocity), or 0: the source off.
    if (value.empty() || *stop != '\0' || !(v == 0.0 || (v >= 0.001 && v <= 10.0))) {
      err = "'" + item + "': the value must be 0 (off) or a number from 0.001 to 10";
      return false;
    }
    *field = static_cast<float>(v);
  }
  return true;
}

/// The text parseModeConstraints reads back into m ("" when m sets nothing).
inline std::string modeConstraintsText(const core::ModeConstraints& m) {
  std::string out;
  const auto add = [&out](const char* key, float v) {
    if (v < 0.0f) return;
    char buf[48];
    std::snprintf(buf, sizeof buf, "%s%s=%g", out.empty() ? "" : ",", key, static_cast<double>(v));
    out += buf;
  };
  add("standstill-std", m.standstill_accel_std_mps2);
  add("speed-sigma", m.speed_sigma_mps);
  add("direction-sigma", m.direction_sigma_mps);
  return out;
}

inline std::array<std::string, 3> FilterOptions::defaultModeTexts() {
  const core::PedestrianConfig pc;
  return {modeConstraintsText(pc.by_mode[0]), modeConstraintsText(pc.by_mode[1]), modeConstraintsText(pc.by_mode[2])};
}

inline void addFilterOptions(CLI::App* cmd, FilterOptions& o) {
  cmd->add_option("--noise", o.noise,
                  "eskf: the IMU noise model: phone (docs/eskf.md) or a simulated sensor's: gx3-35, galaxy-s5, "
                  "iphone-4")
      ->check(CLI::IsMember({"phone", "gx3-35", "galaxy-s5", "iphone-4"}))
      ->capture_default_str();
  cmd->add_option("--noise-scale", o.noise_scale, "eskf: multiplies every noise density (unmodelled errors)")
      ->check(finiteRange(0.01, 1000.0))
      ->capture_default_str();
  cmd->add_option("--gate", o.gate_chi2, "eskf: innovation gate, chi-square of 3 degrees of freedom (0: off)")
      ->check(finiteRange(0.0, 1e6))
      ->capture_default_str();
  cmd->add_option("--huber", o.huber_k,
                  "eskf: a fix farther than this many sigma from the estimate is weighed down (Huber), not fused in "
                  "full (0: off)")
      ->check(finiteRange(0.0, 100.0))
      ->capture_default_str();
  cmd->add_option("--radius-scale", o.radius_scale,
                  "eskf: the r95_m column is this times the 95 % radius of the covariance scaled as learnt (docs/accuracy.md, "
                  "\"Uncertainty\")")
      ->check(finiteRange(0.01, 100.0))
      ->capture_default_str();
  cmd->add_option("--radius-learning", o.radius_learning,
                  "eskf: the radius's scale is learnt from the fixes' innovations, settling over this many fixes "
                  "(0: it stays --radius-scale)")
      ->check(finiteRange(0, 1000))
      ->capture_default_str();
  cmd->add_option("--fix-noise-learning", o.fix_noise_learning,
                  "eskf: the position fixes' noise is learnt from their post-fit residuals, settling over this many "
                  "fixes, and their stated sigma scaled by it (0: the stated sigma as given)")
      ->check(finiteRange(0, 1000))
      ->capture_default_str();
  cmd->add_option("--attitude-floor-deg", o.attitude_floor_deg,
                  "eskf: least attitude sigma a fix is trusted with, deg (the fix frame's misalignment and time offset)")
      ->check(finiteRange(0.0, 90.0))
      ->capture_default_str();
  cmd->add_option("--accel-noise", o.accel_noise,
                  "eskf: velocity random walk, m/s/sqrt(s) (irbnav noise's VRW), instead of the model's")
      ->check(finiteRange(0.0, 100.0));
  cmd->add_option("--gyro-noise", o.gyro_noise,
                  "eskf: angle random walk, rad/sqrt(s) (irbnav noise's ARW), instead of the model's")
      ->check(finiteRange(0.0, 10.0));
  cmd->add_option("--ped-vertical-sigma", o.ped_vertical_sigma, "eskf-ped: level walking, sigma of v_up = 0, m/s")
      ->check(finiteRange(0.001, 10.0))
      ->capture_default_str();
  cmd->add_option("--ped-speed-sigma", o.ped_speed_sigma,
                  "eskf-ped: sigma of the horizontal speed against the walking speed learnt at the fixes, m/s")
      ->check(finiteRange(0.001, 10.0))
      ->capture_default_str();
  cmd->add_option("--ped-learning-max-sigma", o.ped_learning_max_sigma,
                  "eskf-ped: a fix teaches the walking speed and direction only while the filter's horizontal "
                  "velocity sigma after it is below this, m/s")
      ->check(finiteRange(0.001, 10.0))
      ->capture_default_str();
  cmd->add_option("--ped-max-gyro-rms", o.ped_max_gyro_rms,
                  "eskf-ped: the constraints pause while the gyro's rms rate over 2 s exceeds this, rad/s (a phone "
                  "swinging in the hand; 0: never pause)")
      ->check(finiteRange(0.0, 100.0))
      ->capture_default_str();
  cmd->add_option("--ped-noise-inflation", o.ped_noise_inflation,
                  "eskf-ped: multiplies every noise density (on top of --noise-scale) while the constraints are on")
      ->check(finiteRange(0.01, 100.0))
      ->capture_default_str();
  cmd->add_option("--ped-gyro-inflation", o.ped_gyro_inflation,
                  "eskf-ped: multiplies the gyro's white noise density too (on top of --ped-noise-inflation)")
      ->check(finiteRange(0.1, 100.0))
      ->capture_default_str();
  cmd->add_option("--ped-standstill-std", o.ped_standstill_std,
                  "eskf-ped: the walker stands while the specific force's magnitude varies by less than this "
                  "(standard deviation over 0.5 s), m/s^2, and zero velocity is fused (0: never)")
      ->check(finiteRange(0.0, 10.0))
      ->capture_default_str();
  cmd->add_option("--ped-speed-window", o.ped_speed_window,
                  "eskf-ped: the walking speed constrains the mean velocity over this window, s (0: the "
                  "instantaneous velocity; at most 1 s)")
      ->check(finiteRange(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--ped-direction-sigma", o.ped_direction_sigma,
                  "eskf-ped: sigma of the velocity across the walking direction learnt in the phone's frame at the "
                  "fixes, m/s (0: not constrained)")
      ->check(finiteRange(0.0, 10.0))
      ->capture_default_str();
  const char* mode_help[3] = {"held steady in front (texting, augmented reality)", "at the ear (phoning)",
                              "swinging in the hand"};
  for (std::size_t i = 0; i < 3; ++i) {
    cmd->add_option(kModeOptionNames[i], o.ped_by_mode[i],
                    std::string("eskf-ped: the constraints while the phone is detected ") + mode_help[i] +
                        " (docs/eskf.md, \"Carrying mode\"): standstill-std=V,speed-sigma=V,direction-sigma=V, any "
                        "of them, each instead of the --ped- option of that name (0: that source off in the mode; "
                        "\"\": the --ped- options' values)")
        ->capture_default_str()
        ->check([](const std::string& text) {
          core::ModeConstraints m;
          std::string err;
          return parseModeConstraints(text, m, err) ? std::string() : err;
        });
  }
  cmd->add_option("--ped-standstill-sigma", o.ped_standstill_sigma,
                  "eskf-ped: sigma of the zero velocity fused while standing, m/s")
      ->check(finiteRange(0.001, 10.0))
      ->capture_default_str();
  cmd->add_option("--lever-arm-m", o.lever_arm_m,
                  "eskf: the fixes' reference point (camera, motion-capture body) from the IMU in the IMU's frame, "
                  "X,Y,Z in m, each within ±2 (irbnav lever-arm estimates it from a walk with a reference); the "
                  "trajectory is that point's (default 0,0,0: the IMU's)")
      ->delimiter(',')
      ->expected(3)
      ->check(CLI::Validator(
          [](std::string& text) {
            char* end = nullptr;
            const double v = std::strtod(text.c_str(), &end);
            const bool ok = end != text.c_str() && *end == '\0' && std::isfinite(v) && std::fabs(v) <= 2.0;
            return ok ? std::string() : "'" + text + "': expected a number of metres within -2 to 2";
          },
          "within ±2 m"));
}

/// The lever arm is the filter's (eskf, eskf-ped); "" when the options fit `method`, else the message.
inline std::string leverArmMethodError(const FilterOptions& o, const std::string& method) {
  if (o.lever_arm_m.empty() || method == "eskf" || method == "eskf-ped") return {};
  return "--lever-arm-m applies to --method eskf or eskf-ped (the filter's fixes)";
}

/// "--lever-arm-m X,Y,Z" when it is set (a live run's replay command), "" otherwise.
inline std::string leverArmArguments(const FilterOptions& o) {
  if (o.lever_arm_m.size() != 3) return {};
  return fmt::format(" --lever-arm-m {},{},{}", o.lever_arm_m[0], o.lever_arm_m[1], o.lever_arm_m[2]);
}

inline core::FilterNavigatorConfig filterConfig(const FilterOptions& o) {
  core::FilterNavigatorConfig c;
  const core::SensorGrade* grade = core::findSensorGrade(o.noise.c_str());
  if (grade != nullptr) {
    c.filter.noise = core::processNoiseFromGrade(*grade, o.noise_scale);
  } else {
    core::ProcessNoise& n = c.filter.noise;
    n.accel_white_mps2_per_sqrt_hz *= o.noise_scale;
    n.gyro_white_radps_per_sqrt_hz *= o.noise_scale;
    n.accel_bias_walk_mps2_per_sqrt_s *= o.noise_scale;
    n.gyro_bias_walk_radps_per_sqrt_s *= o.noise_scale;
  }
  if (o.accel_noise > 0.0) c.filter.noise.accel_white_mps2_per_sqrt_hz = o.accel_noise;
  if (o.gyro_noise > 0.0) c.filter.noise.gyro_white_radps_per_sqrt_hz = o.gyro_noise;
  c.filter.gate_chi2 = o.gate_chi2;
  c.filter.fix_huber_k = o.huber_k;
  c.filter.radius_scale = o.radius_scale;
  c.filter.radius_learning_fixes = o.radius_learning;
  c.filter.fix_noise_learning_fixes = o.fix_noise_learning;
  c.filter.pedestrian.vertical_sigma_mps = o.ped_vertical_sigma;
  c.filter.pedestrian.speed_sigma_mps = o.ped_speed_sigma;
  c.filter.pedestrian.speed_learning_max_sigma_mps = o.ped_learning_max_sigma;
  c.filter.pedestrian.max_gyro_rms_radps = o.ped_max_gyro_rms;
  c.filter.pedestrian.noise_inflation = o.ped_noise_inflation;
  c.filter.pedestrian.gyro_noise_inflation = o.ped_gyro_inflation;
  c.filter.pedestrian.standstill_accel_std_mps2 = o.ped_standstill_std;
  c.filter.pedestrian.standstill_sigma_mps = o.ped_standstill_sigma;
  c.filter.pedestrian.speed_window_us = hal::secondsToDuration(o.ped_speed_window);
  c.filter.pedestrian.direction_sigma_mps = o.ped_direction_sigma;
  for (std::size_t i = 0; i < 3; ++i) {
    std::string err;  // checked by the option's validator
    parseModeConstraints(o.ped_by_mode[i], c.filter.pedestrian.by_mode[i], err);
  }
  c.filter.min_sigma_att_rad = o.attitude_floor_deg * M_PI / 180.0;
  for (std::size_t i = 0; i < 3 && i < o.lever_arm_m.size(); ++i) {
    c.filter.fix_lever_arm_b_m[i] = static_cast<float>(o.lever_arm_m[i]);
  }
  return c;
}

}  // namespace irbnav::tools
