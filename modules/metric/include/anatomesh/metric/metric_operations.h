// Operations on Riemannian metric tensors (METHOD.md §3, §5; Frey 2004 §4.1, §5.2): eigen
// decomposition, size-linear interpolation, intersection by simultaneous reduction, edge length
// integrated along the edge, and triangle quality in a metric.  They are the remesher's inner-loop
// primitives, so everything here is inline, allocation-free and works on plain values.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "anatomesh/core/metric.h"
#include "anatomesh/core/vector3.h"

namespace anatomesh {

// M = Σ values[i] · vectors[i] vectors[i]ᵀ, vectors orthonormal, values ascending.
struct SymmetricEigen {
  std::array<double, 3> values{};
  std::array<Vector3, 3> vectors{};
};

// Cyclic Jacobi rotations: for a 3x3 symmetric matrix a handful of sweeps reach machine precision
// and, unlike the closed-form cubic, it keeps orthonormal vectors for repeated eigenvalues (the
// isotropic metrics that are everywhere on flat and spherical parts).
inline SymmetricEigen eigen_decomposition(const SymmetricMatrix3& m) {
  double a[3][3] = {{m.xx, m.xy, m.xz}, {m.xy, m.yy, m.yz}, {m.xz, m.yz, m.zz}};
  double v[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const double scale = std::fabs(m.xx) + std::fabs(m.yy) + std::fabs(m.zz) + std::fabs(m.xy) + std::fabs(m.xz) + std::fabs(m.yz);
  for (int sweep = 0; sweep < 32; ++sweep) {
    const double off = std::fabs(a[0][1]) + std::fabs(a[0][2]) + std::fabs(a[1][2]);
    if (off <= 1e-17 * scale || off == 0.0) break;
    for (int p = 0; p < 2; ++p) {
      for (int q = p + 1; q < 3; ++q) {
        if (a[p][q] == 0.0) continue;
        const double theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
        const double t = (theta >= 0 ? 1.0 : -1.0) / (std::fabs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0);
        const double s = t * c;
        for (int k = 0; k < 3; ++k) {  // columns p, q of a·J
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; ++k) {  // rows p, q of Jᵀ·a
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 3; ++k) {
          const double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq;
          v[k][q] = s * vkp + c * vkq;
        }
      }
    }
  }
  SymmetricEigen result;
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int i, int j) { return a[i][i] < a[j][j]; });
  for (int i = 0; i < 3; ++i) {
    result.values[i] = a[order[i]][order[i]];
    result.vectors[i] = {v[0][order[i]], v[1][order[i]], v[2][order[i]]};
  }
  return result;
}

// Σ values[i] · vectors[i] vectors[i]ᵀ.
inline SymmetricMatrix3 compose_symmetric(const std::array<double, 3>& values, const std::array<Vector3, 3>& vectors) {
  SymmetricMatrix3 m{0, 0, 0, 0, 0, 0};
  for (int i = 0; i < 3; ++i) {
    const Vector3& e = vectors[i];
    const double l = values[i];
    m.xx += l * e.x * e.x; m.xy += l * e.x * e.y; m.xz += l * e.x * e.z;
    m.yy += l * e.y * e.y; m.yz += l * e.y * e.z; m.zz += l * e.z * e.z;
  }
  return m;
}

// The metric whose unit ball is the ellipsoid with semi-axes h1·t1, h2·t2, hn·n
// (M = R diag(1/h1², 1/h2², 1/hn²) Rᵀ, R = [t1 t2 n] orthonormal).
inline SymmetricMatrix3 metric_from_sizes(const Vector3& t1, const Vector3& t2, const Vector3& n, double h1, double h2, double hn) {
  return compose_symmetric({1.0 / (h1 * h1), 1.0 / (h2 * h2), 1.0 / (hn * hn)}, {t1, t2, n});
}

// M^power for a positive definite M (power −1/2 gives the "size tensor" that interpolates linearly).
inline SymmetricMatrix3 metric_power(const SymmetricMatrix3& m, double power) {
  const SymmetricEigen e = eigen_decomposition(m);
  return compose_symmetric({std::pow(e.values[0], power), std::pow(e.values[1], power), std::pow(e.values[2], power)}, e.vectors);
}

inline SymmetricMatrix3 operator+(const SymmetricMatrix3& a, const SymmetricMatrix3& b) {
  return {a.xx + b.xx, a.xy + b.xy, a.xz + b.xz, a.yy + b.yy, a.yz + b.yz, a.zz + b.zz};
}
inline SymmetricMatrix3 operator*(double s, const SymmetricMatrix3& a) {
  return {s * a.xx, s * a.xy, s * a.xz, s * a.yy, s * a.yz, s * a.zz};
}

// Size of M along the unit direction u: 1/sqrt(uᵀMu).
inline double directional_size(const SymmetricMatrix3& m, const Vector3& unit) { return 1.0 / std::sqrt(m.quadratic_form(unit)); }

// Smallest and largest size of M (over all directions).
inline std::array<double, 2> size_range(const SymmetricMatrix3& m) {
  const SymmetricEigen e = eigen_decomposition(m);
  return {1.0 / std::sqrt(e.values[2]), 1.0 / std::sqrt(e.values[0])};
}

// Size-linear interpolation (METHOD.md §3): M(t) = ((1−t)·S_A + t·S_B)^(−2) with S = M^(−1/2).
// Callers interpolating many times along one edge pass the size tensors directly.
inline SymmetricMatrix3 interpolate_size_tensors(const SymmetricMatrix3& size_a, const SymmetricMatrix3& size_b, double t) {
  return metric_power((1.0 - t) * size_a + t * size_b, -2.0);
}
inline SymmetricMatrix3 interpolate_metric(const SymmetricMatrix3& a, const SymmetricMatrix3& b, double t) {
  if (a == b) return a;
  return interpolate_size_tensors(metric_power(a, -0.5), metric_power(b, -0.5), t);
}

// M1 ∩ M2 by simultaneous reduction (Frey 2004 §5.2): the largest metric whose unit ball lies in
// both unit balls, i.e. vᵀ(M1∩M2)v ≥ max(vᵀM1v, vᵀM2v).  Computed in the frame where M1 is the
// identity: N = M1^(−1/2) M2 M1^(−1/2) = Q diag(μ) Qᵀ, then M1∩M2 = M1^(1/2) Q diag(max(1, μ)) Qᵀ M1^(1/2),
// the same matrix as P⁻ᵀ diag(max(λ_i, μ_i)) P⁻¹ with P = M1^(−1/2) Q, but with symmetric
// eigenproblems only (no non-symmetric M1⁻¹M2), which stays accurate for nearly equal metrics.
inline SymmetricMatrix3 intersect_metrics(const SymmetricMatrix3& m1, const SymmetricMatrix3& m2) {
  const SymmetricEigen e1 = eigen_decomposition(m1);
  std::array<double, 3> root{}, inverse_root{};
  for (int i = 0; i < 3; ++i) {
    root[i] = std::sqrt(e1.values[i]);
    inverse_root[i] = 1.0 / root[i];
  }
  // N = M1^(−1/2) M2 M1^(−1/2) in M1's eigenbasis: N_ij = b_iᵀ M2 b_j with b_i = e_i/√λ_i.
  Vector3 b[3];
  for (int i = 0; i < 3; ++i) b[i] = e1.vectors[i] * inverse_root[i];
  const Vector3 m2b0 = m2 * b[0], m2b1 = m2 * b[1], m2b2 = m2 * b[2];
  const SymmetricMatrix3 n{dot(b[0], m2b0), dot(b[0], m2b1), dot(b[0], m2b2), dot(b[1], m2b1), dot(b[1], m2b2), dot(b[2], m2b2)};
  const SymmetricEigen en = eigen_decomposition(n);
  // Back: M = Aᵀ Q diag(max(1,μ)) Qᵀ A with A = diag(√λ) Eᵀ, i.e. vectors w_i = E diag(√λ) q_i.
  SymmetricMatrix3 result{0, 0, 0, 0, 0, 0};
  for (int i = 0; i < 3; ++i) {
    const Vector3& q = en.vectors[i];
    const Vector3 w = e1.vectors[0] * (root[0] * q.x) + e1.vectors[1] * (root[1] * q.y) + e1.vectors[2] * (root[2] * q.z);
    const double value = std::max(1.0, en.values[i]);
    result = result + compose_symmetric({value, 0.0, 0.0}, {w, Vector3{}, Vector3{}});
  }
  return result;
}

// Length of AB in a metric whose size along AB varies linearly between the end sizes
// h_A = 1/sqrt(uᵀM_A u) and h_B (u the unit direction): ∫₀¹ L/h(t) dt = L·ln(h_B/h_A)/(h_B−h_A),
// the closed form MMG uses.  Exact for isotropic metrics under METHOD.md's size-linear
// interpolation, and for anisotropic ones sharing a frame with the edge along one of its axes;
// otherwise the interpolated metric's size along AB is only close to linear (measured within a
// few percent for moderately rotating pairs) and edge_length_quadrature is the reference.
inline double edge_length(const Vector3& a, const Vector3& b, const SymmetricMatrix3& metric_a, const SymmetricMatrix3& metric_b) {
  const Vector3 edge = b - a;
  const double length_a = std::sqrt(metric_a.quadratic_form(edge));  // = L / h_A
  const double length_b = std::sqrt(metric_b.quadratic_form(edge));  // = L / h_B
  // With r = h_B/h_A = length_a/length_b: L ln r /(h_B − h_A) = length_a · ln r / (r − 1).
  if (length_b <= 0.0 || length_a <= 0.0) return 0.0;
  const double ratio = length_a / length_b;
  if (std::fabs(ratio - 1.0) < 1e-6) return 0.5 * (length_a + length_b);  // ln r/(r−1) → 1
  return length_a * std::log(ratio) / (ratio - 1.0);
}

// ∫₀¹ sqrt(ABᵀ M(t) AB) dt with the size-linear interpolated metric M(t), by 5-point
// Gauss–Legendre quadrature (exact for polynomials of degree 9; the integrand is smooth): the
// definition of METHOD.md §3 itself, for checks and for strongly rotating anisotropic pairs.
inline double edge_length_quadrature(const Vector3& a, const Vector3& b, const SymmetricMatrix3& metric_a,
                                     const SymmetricMatrix3& metric_b) {
  static constexpr double kNodes[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640};
  static constexpr double kWeights[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                                         0.2369268850561891};
  const Vector3 edge = b - a;
  if (metric_a == metric_b) return std::sqrt(metric_a.quadratic_form(edge));
  const SymmetricMatrix3 size_a = metric_power(metric_a, -0.5);
  const SymmetricMatrix3 size_b = metric_power(metric_b, -0.5);
  double sum = 0.0;
  for (int i = 0; i < 5; ++i) {
    const double t = 0.5 * (kNodes[i] + 1.0);
    sum += kWeights[i] * std::sqrt(interpolate_size_tensors(size_a, size_b, t).quadratic_form(edge));
  }
  return 0.5 * sum;
}

// Shape quality of triangle (p0, p1, p2) in one metric: 4√3·area_M / Σ l_M(e)², 1 for a triangle
// equilateral in M, 0 for a flat one; area_M from the Gram determinant of two edges in M.
inline double triangle_quality_in_metric(const Vector3& p0, const Vector3& p1, const Vector3& p2, const SymmetricMatrix3& m) {
  const Vector3 u = p1 - p0, v = p2 - p0, w = p2 - p1;
  const double uu = m.quadratic_form(u), vv = m.quadratic_form(v), ww = m.quadratic_form(w);
  const double uv = dot(u, m * v);
  const double gram = std::max(0.0, uu * vv - uv * uv);
  const double sum = uu + vv + ww;
  if (sum <= 0.0) return 0.0;
  return 4.0 * std::sqrt(3.0) * 0.5 * std::sqrt(gram) / sum;
}

// METHOD.md §5's q_H(K): the quality in the metric of each vertex, the minimum of the three.
inline double triangle_quality(const Vector3& p0, const Vector3& p1, const Vector3& p2, const SymmetricMatrix3& m0,
                               const SymmetricMatrix3& m1, const SymmetricMatrix3& m2) {
  return std::min({triangle_quality_in_metric(p0, p1, p2, m0), triangle_quality_in_metric(p0, p1, p2, m1),
                   triangle_quality_in_metric(p0, p1, p2, m2)});
}

}  // namespace anatomesh
