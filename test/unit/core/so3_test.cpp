#include "irbnav/core/so3.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::core::expQuat;
using irbnav::core::hat;
using irbnav::core::logQuat;
using irbnav::core::Quat;
using irbnav::core::Vec3;

namespace {

template <typename S>
void checkExpMatchesAngleAxis(const Vec3<S>& phi, double tol) {
  const Quat<S> q = expQuat<S>(phi);
  const S angle = phi.norm();
  const Quat<S> ref = angle > S(0) ? Quat<S>(Eigen::AngleAxis<S>(angle, phi / angle)) : Quat<S>::Identity();
  DOUBLES_EQUAL(1.0, static_cast<double>(q.norm()), tol);
  DOUBLES_EQUAL(0.0, static_cast<double>(irbnav::core::angleBetween<S>(q, ref)), tol);
}

template <typename S>
void checkRoundTrip(const Vec3<S>& phi, double tol) {
  const Vec3<S> back = logQuat<S>(expQuat<S>(phi));
  DOUBLES_EQUAL(0.0, static_cast<double>((back - phi).norm()), tol);
}

}  // namespace

TEST_GROUP(So3){};

TEST(So3, HatIsTheCrossProduct) {
  const Vec3<double> v(0.3, -1.2, 2.5);
  const Vec3<double> w(-0.7, 0.4, 1.1);
  DOUBLES_EQUAL(0.0, (hat<double>(v) * w - v.cross(w)).norm(), 1e-15);
}

TEST(So3, ExpOfZeroIsIdentityExactly) {
  const Quat<double> q = expQuat<double>(Vec3<double>::Zero());
  CHECK_EQUAL(1.0, q.w());
  CHECK_EQUAL(0.0, q.vec().norm());
  const Quat<float> qf = expQuat<float>(Vec3<float>::Zero());
  CHECK_EQUAL(1.0f, qf.w());
}

TEST(So3, ExpMatchesAngleAxisAcrossScalesDouble) {
  for (double scale : {1e-12, 1e-6, 1e-4, 1e-3, 0.1, 1.0, 3.0}) {
    checkExpMatchesAngleAxis<double>(Vec3<double>(0.3, -0.5, 0.8).normalized() * scale, 1e-14);
  }
}

TEST(So3, ExpMatchesAngleAxisAcrossScalesFloat) {
  for (float scale : {1e-6f, 1e-3f, 0.05f, 1.0f, 3.0f}) {
    checkExpMatchesAngleAxis<float>(Vec3<float>(0.3f, -0.5f, 0.8f).normalized() * scale, 5e-7);
  }
}

TEST(So3, SeriesBranchMatchesTheClosedFormAtItsThreshold) {
  // Just below kExpSeriesAngleRad the series is used, just above the closed form; across the series'
  // range both must match the closed form evaluated in long double to the rounding of double.
  const double th = irbnav::core::kExpSeriesAngleRad;
  const Vec3<double> u = Vec3<double>(1.0, 2.0, -2.0).normalized();
  for (double f : {1e-9, 1e-4, 0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 0.999999, 1.000001}) {
    const Vec3<double> phi = u * th * f;
    const long double t = static_cast<long double>(phi.norm());
    const long double w = std::cos(t / 2.0L);
    const long double k = std::sin(t / 2.0L) / t;
    const Quat<double> q = expQuat<double>(phi);
    DOUBLES_EQUAL(static_cast<double>(w), q.w(), 2.3e-16);
    DOUBLES_EQUAL(static_cast<double>(k * phi.x()), q.x(), 1.2e-16 * std::fabs(phi.x()));
  }
}

TEST(So3, LogInvertsExpDouble) {
  for (double scale : {0.0, 1e-10, 1e-5, 0.01, 0.5, 2.0, 3.1}) {
    checkRoundTrip<double>(Vec3<double>(-0.2, 0.9, 0.4).normalized() * scale, 1e-13);
  }
}

TEST(So3, LogInvertsExpFloat) {
  for (float scale : {0.0f, 1e-5f, 0.01f, 0.5f, 2.0f}) {
    checkRoundTrip<float>(Vec3<float>(-0.2f, 0.9f, 0.4f).normalized() * scale, 2e-6);
  }
}

TEST(So3, LogTakesTheShorterRotation) {
  // q and -q are the same rotation: the log must give the angle in [0, π] for both.
  const Vec3<double> phi(0.0, 0.0, 1.0);
  const Quat<double> q = expQuat<double>(phi);
  const Quat<double> minus_q(-q.w(), -q.x(), -q.y(), -q.z());
  DOUBLES_EQUAL(0.0, (logQuat<double>(minus_q) - phi).norm(), 1e-15);
}

TEST(So3, ComposesBodyIncrementsOnTheRight) {
  // q_nb ⊗ Exp(φ_b) rotates about the body axis: yaw 90° then a body-x roll is a roll about north.
  const Quat<double> q_nb = expQuat<double>(Vec3<double>(0, 0, M_PI / 2));
  const Quat<double> q = q_nb * expQuat<double>(Vec3<double>(0.1, 0, 0));
  const Vec3<double> body_x_in_n = q * Vec3<double>::UnitX();
  DOUBLES_EQUAL(0.0, (body_x_in_n - Vec3<double>::UnitY()).norm(), 1e-15);
}
