// Real spherical harmonics in the basis of Ramamoorthi & Hanrahan 2001 [RH01] (issue #22):
// (x, y, z) = (sin θ cos φ, sin θ sin φ, cos θ) and
//   Y_l0 = K_l0 P_l^0(z),  Y_lm = √2 K_lm P_l^m(z) cos(mφ),  Y_l,−m = √2 K_lm P_l^m(z) sin(mφ)
// for m > 0, K_lm = √((2l+1)/(4π) (l−m)!/(l+m)!), P_l^m without the Condon–Shortley phase, so
// that Y_00 = 0.282095, (Y_1,−1, Y_10, Y_11) = 0.488603 (y, z, x), Y_2,−2 = 1.092548 xy,
// Y_2,−1 = 1.092548 yz, Y_20 = 0.315392 (3z² − 1), Y_21 = 1.092548 xz,
// Y_22 = 0.546274 (x² − y²): RH01's table's coefficients are in this basis.
//
// A zonal kernel B(n·ω) with Legendre coefficients β_l = 2π ∫ B(t) P_l(t) dt acts on a
// function Σ L_lm Y_lm by Funk–Hecke: ∫ B(n·ω) L(ω) dω = Σ β_l L_lm Y_lm(n).
#pragma once

#include <cstddef>
#include <vector>

namespace sss {

constexpr std::size_t sh_count(int lmax) {
  return static_cast<std::size_t>((lmax + 1) * (lmax + 1));
}
constexpr std::size_t sh_index(int l, int m) { return static_cast<std::size_t>(l * l + l + m); }

// Y_lm(x, y, z) for l ≤ lmax at sh_index(l, m) of `out` (resized to sh_count(lmax)); the
// direction must be of unit length. Normalised associated Legendre recurrences (stable to
// high orders), the azimuth through (x + iy)^m, so that the poles need no division.
void real_sh(int lmax, double x, double y, double z, std::vector<double>& out);

// Rotates coefficients of a function L(ω) about +z by `angle_rad` (the function at azimuth φ
// moves to φ + angle): per order m > 0, (a, b) of (cos mφ, sin mφ) become
// (a cos mα − b sin mα, a sin mα + b cos mα).
void rotate_sh_about_z(int lmax, double angle_rad, double* coefficients, std::size_t stride = 1);

}  // namespace sss
