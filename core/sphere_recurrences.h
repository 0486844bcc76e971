/* The recurrences of the sphere series, written once in plain C so that the C++ core and
 * the OpenCL kernels use the same steps (PHYSICS.md §5). Macros, so that they apply to
 * any real or vector type (long double, double, float, double8, ...). nu = m + 1/2.
 * SSS_FMA(a, b, c) = a*b + c; define it before including to force a fused form. */
#ifndef SSS_SPHERE_RECURRENCES_H
#define SSS_SPHERE_RECURRENCES_H

#ifndef SSS_FMA
#define SSS_FMA(a, b, c) ((a) * (b) + (c))
#endif

/* s_nu(x) = I_{nu+1}(x)/(x I_nu(x)), backward: s_{nu-1} = 1/(2 nu + x^2 s_nu).
 * Stable downwards; finite at x = 0 where s_nu = 1/(2 nu + 2). */
#define SSS_S_BACKWARD(s_nu, two_nu, x2) (1 / ((two_nu) + (x2) * (s_nu)))

/* Start value for the backward recurrence, from the bound
 * I_{nu+1}/I_nu ~ x/(nu + 1 + sqrt((nu + 1)^2 + x^2)); its error is damped away. */
#define SSS_S_START(nu, x2) (1 / ((nu) + 1 + sqrt(((nu) + 1) * ((nu) + 1) + (x2))))

/* t_nu(x) = x K_{nu+1}(x)/K_nu(x), forward: t_nu = 2 nu + x^2/t_{nu-1}, t_{1/2} = x + 1. */
#define SSS_T_FORWARD(t_prev, two_nu, x2) ((two_nu) + (x2) / (t_prev))

/* Wronskian: I_nu(x) K_nu(x) = 1/(t_nu + x^2 s_nu), -> 1/(2 nu) as x -> 0. */
#define SSS_IK_PRODUCT(t_nu, s_nu, x2) (1 / ((t_nu) + (x2) * (s_nu)))

/* rho_nu(a, c) = I_nu(a)/I_nu(c): rho_{nu+1} = rho_nu (a/c) s_nu(a)/s_nu(c); this is the
 * factor, given 1/s_nu(c). The ratio a/c = r_a/r_c does not depend on k. */
#define SSS_RHO_STEP_FACTOR(a_over_c, s_a, inv_s_c) ((a_over_c) * (s_a) * (inv_s_c))

/* One backward step of Clenshaw's sum of sum_k c_k P_k(1 - u), Reinsch's form.
 * With b_k the Clenshaw sums, e_k = b_k/k (k solves the adjoint recurrence at x = 1),
 * F_k = e_k - e_{k+1} and w_k = u e_k, the Clenshaw step becomes
 *   F_k = ((k+1)/k) F_{k+1} + c_k/k - ((2k+1)/k) w_{k+1},   w_k = w_{k+1} + u F_k,
 * for k = M..1 from F = w = 0; the sum is then c_0 + F_1 - w_1. x = 1 - u is never
 * formed, so small angles keep their digits; three fused multiply-adds a term. The
 * per-order constants alpha_k = (k+1)/k, beta_k = (2k+1)/k, gamma_k = c_k/k are tabled. */
#define SSS_REINSCH_STEP(F, w, u, alpha_k, beta_k, gamma_k)           \
  do {                                                                 \
    (F) = SSS_FMA(-(beta_k), (w), SSS_FMA((alpha_k), (F), (gamma_k))); \
    (w) = SSS_FMA((u), (F), (w));                                      \
  } while (0)

#define SSS_REINSCH_FINISH(F, w, c_0) ((c_0) + (F) - (w))

#endif /* SSS_SPHERE_RECURRENCES_H */
