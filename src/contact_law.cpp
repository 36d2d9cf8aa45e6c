#include "contact_law.h"

#include <cmath>

namespace rolldem {

double normal_spring_energy(NormalLaw law, double k_n, double u_n, double radius_sum) {
  if (u_n <= 0.0) return 0.0;
  if (law == NormalLaw::linear) return 0.5 * k_n * u_n * u_n;
  // integral_0^u k_n v exp(v/s) dv = k_n s [ (u - s) exp(u/s) + s ]; for u << s the bracket
  // cancels badly, so use the series s^2 [ x^2/2 + x^3/3 + x^4/8 + x^5/30 + ... ], x = u/s:
  // term_j = x^j (j-1) / j!  for j >= 2.
  const double s = radius_sum;
  const double x = u_n / s;
  if (x < 0.05) {
    double sum = 0.0, power = x, factorial = 1.0;
    for (int j = 2; j <= 12; ++j) {
      power *= x;
      factorial *= j;
      sum += power * (j - 1) / factorial;
    }
    return k_n * s * s * sum;
  }
  return k_n * s * ((u_n - s) * std::exp(x) + s);
}

}  // namespace rolldem
