#pragma once
/// sin and cos of one angle together, inline, for the FK hot path. Cody–Waite range reduction
/// to [−π/4, π/4] and Taylor polynomials to degree 17/16: absolute error about 2e-16 near the
/// reduced range, growing with |x| through the reduction to below 2e-13 for |x| ≤ 1e3 rad
/// (both checked against std::sin/std::cos in tests/core/kinematics).

#include <cmath>

namespace hg {

struct SinCos {
  double sin, cos;
};

inline SinCos fastSinCos(double x) {
  // π/2 split in three parts so k·π/2 is subtracted without losing bits.
  constexpr double kTwoOverPi = 0.63661977236758134308;
  constexpr double kPiOver2A = 1.57079632673412561417e+00;
  constexpr double kPiOver2B = 6.07710050650619224932e-11;
  constexpr double kPiOver2C = 2.02226624879595063154e-21;
  // Round to nearest by the 1.5·2^52 trick (valid for |x| < 2^50): no libm call, no SSE4.1.
  constexpr double kRoundingShift = 6755399441055744.0;
  const double k = (x * kTwoOverPi + kRoundingShift) - kRoundingShift;
  const double r = ((x - k * kPiOver2A) - k * kPiOver2B) - k * kPiOver2C;
  const double r2 = r * r;
  // Taylor series of sin and cos on [−π/4, π/4], Horner form.
  const double s =
      r *
      (1.0 +
       r2 * (-1.0 / 6 +
             r2 * (1.0 / 120 +
                   r2 * (-1.0 / 5040 + r2 * (1.0 / 362880 +
                                             r2 * (-1.0 / 39916800 +
                                                   r2 * (1.0 / 6227020800 +
                                                         r2 * (-1.0 / 1307674368000 +
                                                               r2 * (1.0 / 355687428096000)))))))));
  const double c =
      1.0 +
      r2 * (-0.5 +
            r2 * (1.0 / 24 +
                  r2 * (-1.0 / 720 +
                        r2 * (1.0 / 40320 +
                              r2 * (-1.0 / 3628800 + r2 * (1.0 / 479001600 +
                                                           r2 * (-1.0 / 87178291200 +
                                                                 r2 * (1.0 / 20922789888000))))))));
  switch (static_cast<long>(k) & 3) {
    case 0:
      return {s, c};
    case 1:
      return {c, -s};
    case 2:
      return {-s, -c};
    default:
      return {-c, s};
  }
}

}  // namespace hg
