// `irbnav selfcheck`: runs closed-form synthetic motions through the strapdown core, in float and double,
// from rate samples and from increment samples, and prints the error against the analytic truth.
#include <cmath>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "finite_range.hpp"
#include "commands.hpp"
#include "irbnav/core/strapdown_check.hpp"

namespace irbnav::tools {

namespace {

struct SelfcheckOptions {
  std::string motion = "walk";
  double duration_s = 60.0;
  int rate_hz = 100;
  std::string scalar = "both";
  std::string input = "both";
  std::string position = "polynomial";
};

// Per minute of motion: well above what the core reaches (docs/accuracy/strapdown.md), far below any
// implementation mistake (a wrong sign, a missing coning term, a time-base slip).
constexpr double kDoubleBoundMPerMin = 0.05;
constexpr double kFloatBoundMPerMin = 0.1;
constexpr double kConingBoundMPerMin = 1.5;

core::SyntheticMotion makeMotion(const std::string& name) {
  if (name == "circle") return core::SyntheticMotion::circle(5.0, 1.0);
  if (name == "coning") return core::SyntheticMotion::coning(0.1, 2.0 * M_PI);
  if (name == "stationary") return core::SyntheticMotion::stationary(0.7, -0.35, 0.52, Eigen::Vector3d(3, -2, 1));
  return core::SyntheticMotion::handheldWalk();
}

int run(const SelfcheckOptions& o) {
  const hal::DurationUs period_us = 1'000'000 / o.rate_hz;
  core::StrapdownConfig cfg;
  cfg.position = o.position == "trapezoidal" ? core::PositionIntegration::kTrapezoidal
                                             : core::PositionIntegration::kPolynomial;
  std::vector<std::string> scalars = o.scalar == "both" ? std::vector<std::string>{"double", "float"}
                                                        : std::vector<std::string>{o.scalar};
  std::vector<hal::ImuKind> inputs;
  if (o.input != "increment") inputs.push_back(hal::ImuKind::kRate);
  if (o.input != "rate") inputs.push_back(hal::ImuKind::kIncrement);

  fmt::print("irbnav selfcheck: motion '{}', {:.1f} s at {} Hz, {} position integration\n", o.motion,
             o.duration_s, o.rate_hz, o.position);
  fmt::print("{:<7} {:<10} {:>7} {:>13} {:>13} {:>13} {:>13} {:>8}\n", "scalar", "input", "steps", "pos end [m]",
             "pos max [m]", "vel max [m/s]", "att max [deg]", "verdict");
  const double minutes = std::max(1.0, o.duration_s / 60.0);
  int failures = 0;
  for (const std::string& s : scalars) {
    for (hal::ImuKind kind : inputs) {
      const core::SyntheticImu imu(makeMotion(o.motion), period_us, kind, core::kStandardGravityMps2);
      const core::StrapdownErrors e = s == "float" ? core::runStrapdownCheck<float>(imu, o.duration_s, cfg)
                                                   : core::runStrapdownCheck<double>(imu, o.duration_s, cfg);
      // Coning at 1 Hz is a stress case of 100 Hz sampling (docs/accuracy/strapdown.md): its own bound.
      const double per_min = o.motion == "coning" ? kConingBoundMPerMin
                                                  : (s == "float" ? kFloatBoundMPerMin : kDoubleBoundMPerMin);
      const double bound = per_min * minutes;
      const bool ok = e.rejected == 0 && std::isfinite(e.pos_max_m) && e.pos_max_m < bound;
      failures += ok ? 0 : 1;
      fmt::print("{:<7} {:<10} {:>7} {:>13.3e} {:>13.3e} {:>13.3e} {:>13.3e} {:>8}\n", s,
                 kind == hal::ImuKind::kRate ? "rate" : "increment", e.steps, e.pos_final_m, e.pos_max_m,
                 e.vel_max_mps, e.att_max_rad * 180.0 / M_PI, ok ? "ok" : "FAIL");
    }
  }
  if (o.motion == "coning") {
    fmt::print("bound: position error below {} m per minute of motion (coning stress case)\n", kConingBoundMPerMin);
  } else {
    fmt::print("bounds: position error below {} m (double) and {} m (float) per minute of motion\n",
               kDoubleBoundMPerMin, kFloatBoundMPerMin);
  }
  fmt::print("{} passed, {} failed\n", static_cast<int>(scalars.size() * inputs.size()) - failures, failures);
  return failures == 0 ? 0 : 1;
}

}  // namespace

CommandAction addSelfcheckCommand(CLI::App& app) {
  auto opts = std::make_shared<SelfcheckOptions>();
  CLI::App* cmd = app.add_subcommand(
      "selfcheck", "Run synthetic motion through the strapdown and print its error against the analytic truth");
  cmd->add_option("--motion", opts->motion, "Synthetic motion")
      ->check(CLI::IsMember({"walk", "circle", "coning", "stationary"}))
      ->capture_default_str();
  cmd->add_option("--duration-s", opts->duration_s, "Length of the run, s")
      ->check(finiteRange(0.1, 3600.0))
      ->capture_default_str();
  cmd->add_option("--rate-hz", opts->rate_hz, "IMU rate, Hz (must divide 1,000,000)")
      ->check(finiteRange(1, 10000))
      ->check(CLI::Validator(
          [](const std::string& v) {
            const int hz = std::stoi(v);
            return 1'000'000 % hz == 0 ? std::string() : "the period must be a whole number of microseconds";
          },
          "DIVIDES_1E6"))
      ->capture_default_str();
  cmd->add_option("--scalar", opts->scalar, "Scalar type of the core")
      ->check(CLI::IsMember({"float", "double", "both"}))
      ->capture_default_str();
  cmd->add_option("--input", opts->input, "Sample kind: rates (f, omega) or increments (dv, dtheta)")
      ->check(CLI::IsMember({"rate", "increment", "both"}))
      ->capture_default_str();
  cmd->add_option("--position", opts->position, "Position integration rule")
      ->check(CLI::IsMember({"polynomial", "trapezoidal"}))
      ->capture_default_str();
  cmd->footer("Exit code 0 when every run is within its bound, 1 otherwise, 2 on bad usage.");
  return [opts]() { return run(*opts); };
}

}  // namespace irbnav::tools
