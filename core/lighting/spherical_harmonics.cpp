#include "lighting/spherical_harmonics.h"

#include <cmath>

namespace sss {

void real_sh(int lmax, double x, double y, double z, std::vector<double>& out) {
  out.assign(sh_count(lmax), 0.0);
  // p_mm = K_mm P_m^m / sin^m θ: K_00 = 1/√(4π), p_mm = √((2m+1)/(2m)) p_{m−1,m−1}.
  double p_mm = 0.5 / std::sqrt(M_PI);
  double re = 1, im = 0;  // (x + iy)^m = sin^m θ (cos mφ + i sin mφ)
  for (int m = 0; m <= lmax; ++m) {
    if (m > 0) {
      p_mm *= std::sqrt((2.0 * m + 1) / (2.0 * m));
      const double r = re * x - im * y;
      im = re * y + im * x;
      re = r;
    }
    // K_lm P_l^m / sin^m θ by the normalised three-term recurrence in l.
    double p_prev = 0, p = p_mm;
    for (int l = m; l <= lmax; ++l) {
      if (l == m + 1) {
        p_prev = p;
        p = std::sqrt(2.0 * m + 3) * z * p_mm;
      } else if (l > m + 1) {
        const double ll = l, mm = m;
        const double a = std::sqrt((4 * ll * ll - 1) / (ll * ll - mm * mm));
        const double b = std::sqrt(((ll - 1) * (ll - 1) - mm * mm) / (4 * (ll - 1) * (ll - 1) - 1));
        const double next = a * (z * p - b * p_prev);
        p_prev = p;
        p = next;
      }
      if (m == 0) {
        out[sh_index(l, 0)] = p;
      } else {
        out[sh_index(l, m)] = M_SQRT2 * p * re;
        out[sh_index(l, -m)] = M_SQRT2 * p * im;
      }
    }
  }
}

void rotate_sh_about_z(int lmax, double angle_rad, double* c, std::size_t stride) {
  for (int m = 1; m <= lmax; ++m) {
    const double cm = std::cos(m * angle_rad), sm = std::sin(m * angle_rad);
    for (int l = m; l <= lmax; ++l) {
      double& a = c[sh_index(l, m) * stride];
      double& b = c[sh_index(l, -m) * stride];
      const double na = a * cm - b * sm, nb = a * sm + b * cm;
      a = na;
      b = nb;
    }
  }
}

}  // namespace sss
