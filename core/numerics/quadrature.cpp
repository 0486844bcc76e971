#include "quadrature.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>

namespace sss {

namespace {

// Each family's rules, built once per n and kept (the references stay valid).
const QuadratureRule& cached_rule(char family, std::size_t n,
                                  void (*build)(QuadratureRule&, std::size_t)) {
  static std::mutex mutex;
  static std::map<std::pair<char, std::size_t>, std::unique_ptr<QuadratureRule>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[{family, n}];
  if (!slot) {
    slot = std::make_unique<QuadratureRule>();
    slot->node.resize(n);
    slot->weight.resize(n);
    build(*slot, n);
  }
  return *slot;
}

void build_gauss_legendre(QuadratureRule& r, std::size_t n) {
  for (std::size_t i = 0; i < (n + 1) / 2; ++i) {
    // Tricomi's approximation of the i-th largest root, then Newton on P_n.
    const double nd = static_cast<double>(n);
    double x = (1 - (nd - 1) / (8 * nd * nd * nd)) * std::cos(M_PI * (i + 0.75) / (nd + 0.5));
    double dp = 1;
    for (int iteration = 0; iteration < 100; ++iteration) {
      double p0 = 1, p1 = x;
      for (std::size_t k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      const double pn = n == 0 ? 1 : (n == 1 ? x : p1), pn1 = n == 1 ? 1 : p0;
      dp = nd * (x * pn - pn1) / (x * x - 1);  // P_n' from P_n and P_{n−1}
      const double step = pn / dp;
      x -= step;
      if (std::fabs(step) <= 1e-17) break;
    }
    const double w = 2 / ((1 - x * x) * dp * dp);
    r.node[n - 1 - i] = x;
    r.node[i] = -x;
    r.weight[n - 1 - i] = r.weight[i] = w;
  }
  if (n % 2 == 1) r.node[n / 2] = 0;  // exactly
}

void build_gauss_laguerre(QuadratureRule& r, std::size_t n) {
  const double nd = static_cast<double>(n);
  // L_n(x) and L_{n−1}(x) by (k+1) L_{k+1} = (2k + 1 − x) L_k − k L_{k−1}.
  auto laguerre = [&](double x, double& ln1) {
    double p0 = 1, p1 = 1 - x;
    for (std::size_t k = 1; k < n; ++k) {
      const double p2 = ((2.0 * k + 1 - x) * p1 - k * p0) / (k + 1.0);
      p0 = p1;
      p1 = p2;
    }
    ln1 = n == 1 ? 1 : p0;
    return n == 0 ? 1 : p1;
  };
  double x = 0;
  for (std::size_t i = 0; i < n; ++i) {
    // Initial guesses: the first two from Stroud & Secrest's fits, then extrapolated from
    // the previous two roots' spacing (the roots' gaps grow slowly).
    if (i == 0) {
      x = 3 / (1 + 2.4 * nd);
    } else if (i == 1) {
      x += 15 / (1 + 2.5 * nd);
    } else {
      const double a = static_cast<double>(i - 1);
      x += (1 + 2.55 * a) / (1.9 * a) * (x - r.node[i - 2]);
    }
    double dl = 1;
    for (int iteration = 0; iteration < 100; ++iteration) {
      double ln1;
      const double ln = laguerre(x, ln1);
      dl = nd * (ln - ln1) / x;  // x L_n' = n (L_n − L_{n−1})
      const double step = ln / dl;
      x -= step;
      if (std::fabs(step) <= 1e-16 * std::max(1.0, x)) break;
    }
    double ln1;
    const double ln = laguerre(x, ln1);
    dl = nd * (ln - ln1) / x;
    r.node[i] = x;
    r.weight[i] = 1 / (x * dl * dl);  // w = 1/(x L_n'(x)²)
  }
}

}  // namespace

const QuadratureRule& gauss_legendre(std::size_t n) { return cached_rule('P', n, build_gauss_legendre); }
const QuadratureRule& gauss_laguerre(std::size_t n) { return cached_rule('L', n, build_gauss_laguerre); }

const KronrodRule& gauss_kronrod_15() {
  // QUADPACK qk15: abscissae and weights for the positive half; the 7-point Gauss nodes
  // are the odd-indexed Kronrod nodes.
  static const KronrodRule rule = [] {
    const double x[8] = {0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
                         0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
                         0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
                         0.207784955007898467600689403773245, 0.0};
    const double wk[8] = {0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
                          0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
                          0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
                          0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
    const double wg[4] = {0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                          0.381830050505118944950369775488975, 0.417959183673469387755102040816327};
    KronrodRule r{};
    for (int i = 0; i < 8; ++i) {
      const double g = (i % 2 == 1) ? wg[i / 2] : 0.0;
      r.node[i] = -x[i];
      r.node[14 - i] = x[i];
      r.kronrod_weight[i] = r.kronrod_weight[14 - i] = wk[i];
      r.gauss_weight[i] = r.gauss_weight[14 - i] = g;
    }
    return r;
  }();
  return rule;
}

PanelEstimate kronrod_panel(const double* f, double half) {
  const KronrodRule& rule = gauss_kronrod_15();
  double kronrod = 0, gauss = 0, absolute = 0;
  for (int i = 0; i < 15; ++i) {
    kronrod += rule.kronrod_weight[i] * f[i];
    gauss += rule.gauss_weight[i] * f[i];
    absolute += rule.kronrod_weight[i] * std::fabs(f[i]);
  }
  const double mean = 0.5 * kronrod;
  double variation = 0;
  for (int i = 0; i < 15; ++i) variation += rule.kronrod_weight[i] * std::fabs(f[i] - mean);
  PanelEstimate out;
  out.value = kronrod * half;
  double error = std::fabs(kronrod - gauss) * half;
  variation *= half;
  if (variation != 0 && error != 0) {
    const double r = 200 * error / variation;
    error = variation * std::min(1.0, r * std::sqrt(r));
  }
  out.error = std::max(error, 50 * DBL_EPSILON * absolute * half);
  return out;
}

}  // namespace sss
