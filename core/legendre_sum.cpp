#include "legendre_sum.h"

#include <algorithm>
#include <cstring>

#include "sphere_recurrences.h"

namespace sss {
namespace {

// Per-order constants of the Reinsch step (sphere_recurrences.h), shared by all samples.
struct OrderTables {
  std::vector<double> alpha, beta, gamma;
  OrderTables(const double* c, std::size_t terms, bool alternate)
      : alpha(terms), beta(terms), gamma(terms) {
    for (std::size_t k = 1; k < terms; ++k) {
      const double kd = static_cast<double>(k);
      alpha[k] = (kd + 1.0) / kd;
      beta[k] = (2.0 * kd + 1.0) / kd;
      gamma[k] = (alternate && (k & 1) ? -c[k] : c[k]) / kd;
    }
  }
};

// One group of kVectors·(lanes of V) samples, all orders, accumulators kept in registers.
template <class V, int kVectors>
__attribute__((always_inline)) inline void reinsch_group(const double* c,
                                                          const OrderTables& tables,
                                                          std::size_t terms,
                                                          const double* u, double* out) {
  constexpr int kLanes = sizeof(V) / sizeof(double);
  V uu[kVectors], F[kVectors], w[kVectors];
  for (int v = 0; v < kVectors; ++v) {
    std::memcpy(&uu[v], u + v * kLanes, sizeof(V));
    F[v] = V{};
    w[v] = V{};
  }
  const double* alpha = tables.alpha.data();
  const double* beta = tables.beta.data();
  const double* gamma = tables.gamma.data();
  for (std::size_t k = terms - 1; k >= 1; --k) {
    const double a_k = alpha[k], b_k = beta[k], g_k = gamma[k];
#pragma GCC unroll 16
    for (int v = 0; v < kVectors; ++v) SSS_REINSCH_STEP(F[v], w[v], uu[v], a_k, b_k, g_k);
  }
  for (int v = 0; v < kVectors; ++v) {
    const V s = SSS_REINSCH_FINISH(F[v], w[v], c[0]);
    std::memcpy(out + v * kLanes, &s, sizeof(V));
  }
}

template <class V, int kVectors>
__attribute__((always_inline)) inline void reinsch_all(const double* c, std::size_t terms,
                                                        const double* u, double* out,
                                                        std::size_t samples, bool alternate) {
  constexpr std::size_t kGroup = kVectors * (sizeof(V) / sizeof(double));
  const OrderTables tables(c, terms, alternate);
  double u_pad[kGroup], out_pad[kGroup];
  for (std::size_t j0 = 0; j0 < samples; j0 += kGroup) {
    const std::size_t n = std::min(kGroup, samples - j0);
    if (n == kGroup) {
      reinsch_group<V, kVectors>(c, tables, terms, u + j0, out + j0);
    } else {
      std::fill(u_pad, u_pad + kGroup, 0.0);
      std::copy(u + j0, u + j0 + n, u_pad);
      reinsch_group<V, kVectors>(c, tables, terms, u_pad, out_pad);
      std::copy(out_pad, out_pad + n, out + j0);
    }
  }
}

typedef double V8 __attribute__((vector_size(64)));
typedef double V4 __attribute__((vector_size(32)));
typedef double V2 __attribute__((vector_size(16)));

#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target("avx512f"))) void legendre_avx512(const double* c, std::size_t terms,
                                                        const double* u, double* out,
                                                        std::size_t samples, bool alternate) {
  reinsch_all<V8, 8>(c, terms, u, out, samples, alternate);
}
__attribute__((target("avx2,fma"))) void legendre_avx2(const double* c, std::size_t terms,
                                                       const double* u, double* out,
                                                       std::size_t samples, bool alternate) {
  reinsch_all<V4, 6>(c, terms, u, out, samples, alternate);
}
#endif
void legendre_generic(const double* c, std::size_t terms, const double* u, double* out,
                      std::size_t samples, bool alternate) {
  reinsch_all<V2, 4>(c, terms, u, out, samples, alternate);
}

}  // namespace

std::vector<std::string> legendre_series_isas() {
  std::vector<std::string> isas;
#if defined(__x86_64__) && defined(__GNUC__)
  if (__builtin_cpu_supports("avx512f")) isas.push_back("avx512f");
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) isas.push_back("avx2+fma");
#endif
  isas.push_back("sse2");
  return isas;
}

const char* legendre_series_isa() {
  static const std::string best = legendre_series_isas().front();
  return best.c_str();
}

void legendre_series_with_isa(const std::string& isa, const double* c, std::size_t terms,
                              const double* u, double* out, std::size_t samples,
                              bool alternate) {
  if (samples == 0) return;
  if (terms == 0) {
    std::fill(out, out + samples, 0.0);
    return;
  }
#if defined(__x86_64__) && defined(__GNUC__)
  if (isa == "avx512f") return legendre_avx512(c, terms, u, out, samples, alternate);
  if (isa == "avx2+fma") return legendre_avx2(c, terms, u, out, samples, alternate);
#endif
  legendre_generic(c, terms, u, out, samples, alternate);
}

void legendre_series(const double* c, std::size_t terms, const double* u, double* out,
                     std::size_t samples, bool alternate) {
  legendre_series_with_isa(legendre_series_isa(), c, terms, u, out, samples, alternate);
}

}  // namespace sss
