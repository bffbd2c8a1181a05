#pragma once
/// @file
/// Simulated inertial sensor errors: the phones of the paper and the GX3-35, for the simulator (docs/accuracy.md, "Simulated walk").
/// A SensorErrorGenerator adds to true samples, per axis: a turn-on bias (drawn once, 1σ), a bias instability
/// (first-order Gauss-Markov with steady-state σ and correlation time τ), and white noise.
///
/// White noise: specified as the σ of one sample at `reference_rate_hz`, i.e. a density
/// N = σ_ref / √f_ref (unit/√Hz); a rate sample at rate f gets σ = N·√f, an increment over dt gets σ = N·√dt.
/// Gauss-Markov: b(k+1) = e^(−Δt/τ)·b(k) + σ_b·√(1 − e^(−2Δt/τ))·w(k) (exact discretisation).
/// Models (units converted to SI with g = 9.80665 m/s²):
///   galaxy-s5, iphone-4: white σ per axis = the paper's Table 2 static RMS (Dabove, Ghinamo, Lingua 2015), taken
///     at 100 Hz (the paper does not state its logging rate: an assumption). Turn-on bias: the zero-g and
///     zero-rate tolerances of a representative consumer 6-axis MEMS part, InvenSense MPU-6000/6050 PS rev 3.4
///     §6.1-6.2 (accel ±50 mg x/y, ±80 mg z; gyro ±20 °/s), taken as 1σ; phones calibrate the gyro offset in
///     the OS, so a recorded phone's raw bias is usually smaller. Bias instability: gyro 20 °/h, the upper end
///     of the 5-20 °/h found over 11 Android phones ("Analysis of MEMS IMU accuracy metrics for Android
///     smartphones", GNSS World of China, 2025, doi 10.12265/j.gnss.2025047); accel 0.1 mg (the same study:
///     below 100 mGal = 1 mm/s²); τ = 100 s (a choice, not a published figure).
///   gx3-35: the 3DM-GX3-35 datasheet: accel 80 µg/√Hz, bias instability ±0.04 mg, initial bias ±0.002 g;
///     gyro 0.03 °/s/√Hz, 18 °/h, ±0.25 °/s; "±" taken as 1σ; τ = 100 s (a choice).
/// Deterministic: the same seed gives the same errors on every platform (PCG32 and Box-Muller, no <random>).
/// Never allocates; not thread-safe.

#include <array>
#include <cstdint>

#include "irbnav/hal/imu_sample.hpp"

namespace irbnav::core {

struct SensorGrade {
  const char* name;
  std::array<double, 3> accel_white_mps2;  ///< σ of one sample at reference_rate_hz, per axis.
  std::array<double, 3> gyro_white_radps;
  double reference_rate_hz;
  std::array<double, 3> accel_turn_on_mps2;  ///< 1σ, per axis.
  std::array<double, 3> gyro_turn_on_radps;
  double accel_instability_mps2;  ///< Gauss-Markov steady-state σ.
  double gyro_instability_radps;
  double instability_tau_s;
};

/// "galaxy-s5", "iphone-4", "gx3-35"; nullptr for another name.
const SensorGrade* findSensorGrade(const char* name);
/// The names of findSensorGrade, comma-separated (for messages).
const char* sensorGradeNames();

/// PCG32 (O'Neill 2014, pcg32 XSH RR): a small, portable, seedable generator.
class Pcg32 {
 public:
  explicit Pcg32(std::uint64_t seed, std::uint64_t stream = 54u);
  std::uint32_t next();
  double uniform();   ///< (0, 1)
  double gaussian();  ///< N(0, 1) by Box-Muller.

 private:
  std::uint64_t state_ = 0, inc_ = 0;
  bool have_spare_ = false;
  double spare_ = 0.0;
};

class SensorErrorGenerator {
 public:
  SensorErrorGenerator(const SensorGrade& grade, std::uint64_t seed);

  /// The sample with errors added (rate or increment, as given). Time steps come from the samples' times.
  hal::ImuSample apply(const hal::ImuSample& truth);

  const std::array<double, 3>& accelBias() const { return accel_bias_; }  ///< Turn-on + instability, now.
  const std::array<double, 3>& gyroBias() const { return gyro_bias_; }

 private:
  void stepBias(double dt_s);

  SensorGrade grade_;
  Pcg32 rng_;
  std::array<double, 3> accel_turn_on_{}, gyro_turn_on_{};
  std::array<double, 3> accel_gm_{}, gyro_gm_{};
  std::array<double, 3> accel_bias_{}, gyro_bias_{};
  hal::TimeUs last_us_ = hal::kTimeUnknownUs;
};

}  // namespace irbnav::core
