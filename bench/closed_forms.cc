#include "closed_forms.h"

#include <cmath>

namespace fabric::bench {

Catenary Irvine(double l0, double ea, double w) {
  const double weight = w * l0;
  auto span = [&](double h) { return h * l0 / ea + 2.0 * h / w * std::asinh(weight / (2.0 * h)); };
  // span(H) grows from 0 to beyond l0 as H grows: bisection on log H
  double lo = 1e-12, hi = 1e6;
  for (int k = 0; k < 300; ++k) {
    const double mid = std::sqrt(lo * hi);
    (span(mid) < l0 ? lo : hi) = mid;
  }
  const double h = std::sqrt(lo * hi);
  const double r = weight / (2.0 * h);
  return {h, w * l0 * l0 / (8.0 * ea) + h / w * (std::sqrt(1.0 + r * r) - 1.0)};
}

namespace {

// RK4 of (θ, θ') from s = 0 with θ'(0) = m; returns the tip and θ'(l) in *end_slope
Tip Shoot(double b, double w, double l, double m, double* end_slope) {
  const int n = 4000;
  const double ds = l / n;
  double th = 0.0, om = m, x = 0.0, z = 0.0;
  auto f = [&](double s, double o, double t, double* dt, double* dom) {
    *dt = o;
    *dom = -w / b * (l - s) * std::cos(t);
  };
  for (int k = 0; k < n; ++k) {
    const double s = k * ds;
    double k1t, k1o, k2t, k2o, k3t, k3o, k4t, k4o;
    f(s, om, th, &k1t, &k1o);
    f(s + ds / 2, om + ds / 2 * k1o, th + ds / 2 * k1t, &k2t, &k2o);
    f(s + ds / 2, om + ds / 2 * k2o, th + ds / 2 * k2t, &k3t, &k3o);
    f(s + ds, om + ds * k3o, th + ds * k3t, &k4t, &k4o);
    const double th_next = th + ds / 6 * (k1t + 2 * k2t + 2 * k3t + k4t);
    x += ds / 2 * (std::cos(th) + std::cos(th_next));
    z -= ds / 2 * (std::sin(th) + std::sin(th_next));
    om += ds / 6 * (k1o + 2 * k2o + 2 * k3o + k4o);
    th = th_next;
  }
  *end_slope = om;
  return {x, z};
}

}  // namespace

Tip HeavyElastica(double rigidity, double weight_per_area, double length) {
  // θ'(l) grows with θ'(0): bisection between 0 and the small-deflection root moment
  double lo = 0.0, hi = weight_per_area * length * length / (2.0 * rigidity);
  double end = 0.0;
  for (int k = 0; k < 80; ++k) {
    const double mid = 0.5 * (lo + hi);
    Shoot(rigidity, weight_per_area, length, mid, &end);
    (end < 0.0 ? lo : hi) = mid;
  }
  return Shoot(rigidity, weight_per_area, length, 0.5 * (lo + hi), &end);
}

double ClampPosition(double length, int nx) { return 0.5 * length / (nx - 1); }

}  // namespace fabric::bench
