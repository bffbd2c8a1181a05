#pragma once
/// @file
/// Velocity and accelerometer bias from three consecutive position fixes (the paper's 6×6 system).
///
/// With the attitude over [t0, t2] fixed (started at the first fix's attitude, reset to the second fix's
/// attitude at t1 if it has one, drift d01 then d12), the strapdown's position is affine in the initial
/// velocity v0 and the accelerometer bias b:
///   p(t1) = P1 + v0 T1 - B1 b,   p(t2) = P2 + v0 T2 - B2 b
/// where P1, P2 are the positions integrated from the first fix with v0 = 0, b = 0, and B1, B2 the
/// double integrals of C_nb (the paper's "IMU double integrals rotated to the navigation frame"). Setting
/// p(t1), p(t2) to the second and third fixes gives
///   [T1 I  -B1] [v0]   [p1 - P1]
///   [T2 I  -B2] [b ] = [p2 - P2].
/// B1 and B2 are the integrator's own bias sensitivity, carried in the same pass as P1 and P2
/// (StrapdownOutputs::kBiasSensitivity: the exact derivative of its steps), so the system is exact for the
/// strapdown the navigator runs, and one pass over [t0, t2] gives it all; the velocity at the last fix is
/// then the affine combination v(t2) = V2 + v0 - B2' b rather than another pass. Solved by SVD; when σmax/σmin exceeds
/// max_condition (standing still, a degenerate geometry, NaN) the bias is kept at `fallback_bias` and the
/// velocity is the least-squares solution of the same six equations (counted by the caller).
/// With the bias off, velocity comes from two fixes exactly: v0 = (p1 - P1) / T1.
/// Never allocates.

#include <cstdint>

#include "irbnav/core/sample_history.hpp"
#include "irbnav/core/strapdown.hpp"
#include "irbnav/core/types.hpp"
#include "irbnav/hal/time.hpp"

namespace irbnav::core {

/// A fix as the estimators see it: where the window's integration starts, or resets its attitude.
template <typename S>
struct FixAnchor {
  hal::TimeUs t_us = 0;
  Vec3<S> p_n_m = Vec3<S>::Zero();
  Quat<S> q_nb = Quat<S>::Identity();
  bool has_attitude = false;
};

template <typename S>
struct VelocityBiasSolution {
  Vec3<S> v0_n_mps = Vec3<S>::Zero();         ///< Velocity at the first fix.
  Vec3<S> v_last_n_mps = Vec3<S>::Zero();     ///< Velocity at the last fix, with the solved bias.
  Vec3<S> accel_bias_b_mps2 = Vec3<S>::Zero();
  double condition = 0.0;                     ///< σmax/σmin of the 6×6 matrix (0 for the 2-fix solve).
  bool ill_conditioned = false;               ///< The fallback was used.
  bool covered = true;                        ///< The history reached every fix time.
  std::uint64_t steps = 0;                    ///< Strapdown steps spent.
};

template <typename S>
class SegmentRunner;

/// The two solves below in parts, for a caller that spreads the work over several calls (the navigator's
/// budget): beginThree() or beginTwo() takes the problem, work() runs the window's pass through `run` for
/// at most `max_steps` strapdown steps a call and is true when the solution is final (the closing solve
/// counts no step). The same operations as the one-call solves, in the same order: the same bits however
/// the work is split. Never allocates.
template <typename S>
class VelocitySolver {
 public:
  void beginThree(const FixAnchor<S>& a0, const FixAnchor<S>& a1, const FixAnchor<S>& a2, const Vec3<S>& drift01,
                  const Vec3<S>& drift12, const Vec3<S>& fallback_bias, double max_condition);
  void beginTwo(const FixAnchor<S>& a0, const FixAnchor<S>& a1, const Vec3<S>& drift01, const Vec3<S>& bias);
  /// The strapdown steps spent are added to *spent.
  bool work(SegmentRunner<S>& run, std::uint64_t max_steps, std::uint64_t* spent);
  const VelocityBiasSolution<S>& solution() const { return out_; }
  hal::TimeUs startUs() const { return a0_.t_us; }  ///< Where the pass starts (the caller keeps it in history).

 private:
  enum class Leg : std::uint8_t { kFirst, kSecond, kDone };
  /// The v0 = 0 (and b = 0) run's values at the window's fixes.
  struct Window {
    Vec3<S> p1 = Vec3<S>::Zero();
    Vec3<S> p2 = Vec3<S>::Zero();
    Vec3<S> v_end = Vec3<S>::Zero();
    Mat3<S> dp1_db = Mat3<S>::Zero();  ///< ∂p(t1)/∂b (three fixes only)
    Mat3<S> dp2_db = Mat3<S>::Zero();  ///< ∂p(t2)/∂b
    Mat3<S> dv_end_db = Mat3<S>::Zero();
    bool covered = true;
  };
  void begin(const FixAnchor<S>& a0, const FixAnchor<S>& a1, const Vec3<S>& drift01, const Vec3<S>& drift12,
             const Vec3<S>& bias);
  void solveThree();
  void solveTwo();

  FixAnchor<S> a0_{};
  FixAnchor<S> a1_{};
  FixAnchor<S> a2_{};
  Vec3<S> drift01_ = Vec3<S>::Zero();
  Vec3<S> drift12_ = Vec3<S>::Zero();
  Vec3<S> bias_ = Vec3<S>::Zero();  ///< The fallback (three fixes) or the given bias (two).
  double max_condition_ = 0.0;
  bool three_ = false;
  bool started_ = false;
  Leg leg_ = Leg::kFirst;
  Window window_{};
  VelocityBiasSolution<S> out_{};
};

/// Three fixes: velocity at a0 and the bias. `fallback_bias` is kept when the system is ill-conditioned.
template <typename S>
VelocityBiasSolution<S> solveVelocityBias(const SampleHistoryBase<S>& history, const StrapdownConfig& strapdown,
                                          const FixAnchor<S>& a0, const FixAnchor<S>& a1, const FixAnchor<S>& a2,
                                          const Vec3<S>& drift01, const Vec3<S>& drift12,
                                          const Vec3<S>& fallback_bias, double max_condition);

/// Two fixes, bias given: velocity at a0 exactly, and at a1.
template <typename S>
VelocityBiasSolution<S> solveVelocityTwoFixes(const SampleHistoryBase<S>& history, const StrapdownConfig& strapdown,
                                              const FixAnchor<S>& a0, const FixAnchor<S>& a1, const Vec3<S>& drift01,
                                              const Vec3<S>& bias);

}  // namespace irbnav::core
