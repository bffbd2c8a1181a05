// `irbnav lever-arm --imu F --truth REF`: the lever arm from the IMU to the point a reference trajectory
// follows, estimated from a walk recorded with both (tools/nav/lever_arm.hpp; docs/eskf.md, "Lever arm").
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "finite_range.hpp"
#include "commands.hpp"
#include "reference_input.hpp"
#include "irbnav/tools/lever_arm.hpp"

namespace irbnav::tools {

namespace {

struct LeverArmCliOptions {
  ReferenceInputOptions in;
  double max_std_error_cm = 2.0;
  int stencil_frames = 3;
};

int run(const LeverArmCliOptions& o) {
  std::string err, format;
  std::vector<hal::ImuSample> imu;
  std::vector<ReferencePose> ref;
  if (!readReferenceInput(o.in, imu, ref, format, err)) {
    fmt::print(stderr, "irbnav lever-arm: {}\n", err);
    return 1;
  }
  LeverArmOptions lo;
  lo.max_std_error_m = o.max_std_error_cm / 100.0;
  lo.stencil_frames = o.stencil_frames;
  const LeverArmEstimate l = estimateLeverArm(imu, ref, lo);
  fmt::print("irbnav lever-arm: {} ({}), {} IMU samples, against {} ({} frames, {} used)\n",
             fmt::join(o.in.input.files, " "), format, imu.size(), o.in.truth, ref.size(), l.frames);
  const bool finite = l.reference_from_imu_b_m.allFinite() && l.std_error_m.allFinite() &&
                      l.accel_bias_b_mps2.allFinite() && std::isfinite(l.rms_with_mps2) &&
                      std::isfinite(l.rms_without_mps2);
  if (l.frames > 0 && finite) {  // a singular fit's numbers are not printed, only its reason
    const Eigen::Vector3d& r = l.reference_from_imu_b_m;
    fmt::print("  the reference point from the IMU, IMU frame: {:.1f}, {:.1f}, {:.1f} cm (standard error {:.1f}, "
               "{:.1f}, {:.1f} cm)\n",
               r.x() * 100.0, r.y() * 100.0, r.z() * 100.0, l.std_error_m.x() * 100.0, l.std_error_m.y() * 100.0,
               l.std_error_m.z() * 100.0);
    fmt::print("  accelerometer bias fitted with it: {:.3f}, {:.3f}, {:.3f} m/s^2; residual rms {:.3f} m/s^2 "
               "({:.3f} without the lever arm)\n",
               l.accel_bias_b_mps2.x(), l.accel_bias_b_mps2.y(), l.accel_bias_b_mps2.z(), l.rms_with_mps2,
               l.rms_without_mps2);
  }
  if (!l.ok) {
    fmt::print(stderr, "irbnav lever-arm: no lever arm: {}\n", l.why);
    return 1;
  }
  const Eigen::Vector3d& r = l.reference_from_imu_b_m;
  fmt::print("  to use it: --lever-arm-m {:.4f},{:.4f},{:.4f} (replay, table, run)\n", r.x(), r.y(), r.z());
  return 0;
}

}  // namespace

CommandAction addLeverArmCommand(CLI::App& app) {
  auto o = std::make_shared<LeverArmCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "lever-arm", "The lever arm from the IMU to the point a reference trajectory follows, from a walk with both");
  addReferenceInputOptions(cmd, o->in);
  cmd->add_option("--max-std-error-cm", o->max_std_error_cm,
                  "Refuse an estimate whose standard error exceeds this on any axis, cm")
      ->check(finiteRange(0.01, 100.0))
      ->capture_default_str();
  addStencilFramesOption(cmd, o->stencil_frames);
  cmd->footer(
      "Least squares of f_b = R_nb^T (a_ref - g) + ([w_dot]x + [w]x^2) l_b + b_a over the reference's frames\n"
      "(docs/eskf.md, \"Lever arm\"): observable only while the walk rotates. The standard error is the scatter\n"
      "of the fits on ten stretches of the walk over sqrt(10). Exit codes: 0 estimated; 1 unreadable input, or\n"
      "an estimate that cannot be trusted (the reason is printed); 2 bad usage.");
  return [o] { return run(*o); };
}

}  // namespace irbnav::tools
