// Quadrature rules on [−1, 1]: Gauss–Legendre of any order, and the 7/15-point
// Gauss–Kronrod pair (Piessens et al. 1983, QUADPACK qk15) whose difference estimates the
// error of a panel.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <queue>
#include <vector>

namespace sss {

struct QuadratureRule {
  std::vector<double> node, weight;  // on [−1, 1], nodes increasing
};

// n-point Gauss–Legendre, nodes by Newton's method on P_n from Tricomi's initial guesses;
// exact for polynomials of degree 2n − 1. Results for each n are computed once and kept.
const QuadratureRule& gauss_legendre(std::size_t n);

// n-point Gauss–Laguerre for ∫₀^∞ e^{−x} f(x) dx (nodes in (0, ∞), increasing; weights
// include e^{−x}): exact for polynomials of degree 2n − 1. Newton's method on L_n from
// asymptotic initial guesses; n ≤ 64 (the weights underflow beyond). Kept once per n.
const QuadratureRule& gauss_laguerre(std::size_t n);

// The Kronrod extension of the 7-point Gauss rule: 15 nodes, exact to degree 22; the
// Gauss weights of the 7 nodes it shares (zero at the others) give the embedded estimate.
struct KronrodRule {
  double node[15], kronrod_weight[15], gauss_weight[15];
};
const KronrodRule& gauss_kronrod_15();

// One 15-point Kronrod panel: its value and QUADPACK's error estimate (qk15): the
// Kronrod–Gauss difference, scaled by (200·difference/variation)^1.5 when that is smaller
// than 1 (the difference bounds the Gauss rule's error; the Kronrod rule's is far
// smaller on smooth integrands), and never below 50 ε of the integral of |f|.
struct PanelEstimate {
  double value = 0, error = 0;
};
// f[i] at the rule's nodes mapped to a panel of half-width `half`.
PanelEstimate kronrod_panel(const double* f, double half);

// Global adaptive integration with 15-point Kronrod panels: starts from the panels between
// consecutive `edges` (increasing), then bisects the panel with the largest estimate until
// the estimates sum to at most max(abs_tol, rel_tol·|value|) or `max_panels` exist.
struct AdaptiveValue {
  double value = 0, error = 0;
  bool converged = false;
};
template <class F>
AdaptiveValue adaptive_kronrod(const F& f, const std::vector<double>& edges, double rel_tol,
                               double abs_tol = 0, std::size_t max_panels = 4000) {
  struct Panel {
    double a, b;
    PanelEstimate e;
    bool operator<(const Panel& o) const { return e.error < o.e.error; }
  };
  const KronrodRule& rule = gauss_kronrod_15();
  auto estimate = [&](double a, double b) {
    double fx[15];
    const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
    for (int i = 0; i < 15; ++i) fx[i] = f(mid + half * rule.node[i]);
    return Panel{a, b, kronrod_panel(fx, half)};
  };
  std::priority_queue<Panel> panels;
  AdaptiveValue out;
  for (std::size_t i = 0; i + 1 < edges.size(); ++i) {
    if (!(edges[i + 1] > edges[i])) continue;
    panels.push(estimate(edges[i], edges[i + 1]));
  }
  auto totals = [&] {
    // Sums over a copy: the queue has no iteration; panels stay few (≤ max_panels).
    std::priority_queue<Panel> copy = panels;
    out.value = out.error = 0;
    for (; !copy.empty(); copy.pop()) {
      out.value += copy.top().e.value;
      out.error += copy.top().e.error;
    }
  };
  totals();
  std::size_t since_total = 0;
  while (!panels.empty() && panels.size() < max_panels) {
    if (out.error <= std::max(abs_tol, rel_tol * std::fabs(out.value))) {
      out.converged = true;
      return out;
    }
    const Panel worst = panels.top();
    panels.pop();
    const double mid = 0.5 * (worst.a + worst.b);
    const Panel left = estimate(worst.a, mid), right = estimate(mid, worst.b);
    out.value += left.e.value + right.e.value - worst.e.value;
    out.error += left.e.error + right.e.error - worst.e.error;
    panels.push(left);
    panels.push(right);
    if (++since_total == 64) {  // the running sums drift by roundings: refresh them
      totals();
      since_total = 0;
    }
  }
  totals();
  out.converged = out.error <= std::max(abs_tol, rel_tol * std::fabs(out.value));
  return out;
}

}  // namespace sss
