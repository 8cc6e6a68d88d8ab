// Properties of the metric primitives: eigen decomposition, interpolation, intersection, lengths
// and qualities, checked against values computed independently here.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <random>

#include "anatomesh/metric/metric_operations.h"

namespace anatomesh {
namespace {

Vector3 random_unit(std::mt19937& random) {
  std::normal_distribution<double> gauss;
  return normalized(Vector3{gauss(random), gauss(random), gauss(random)});
}

// A random orthonormal frame and random sizes in [0.1, 10].
SymmetricMatrix3 random_metric(std::mt19937& random) {
  const Vector3 a = random_unit(random);
  const Vector3 b = normalized(cross(a, random_unit(random)));
  const Vector3 c = cross(a, b);
  std::uniform_real_distribution<double> log_size(std::log(0.1), std::log(10.0));
  return metric_from_sizes(a, b, c, std::exp(log_size(random)), std::exp(log_size(random)), std::exp(log_size(random)));
}

Eigen::Matrix3d to_eigen(const SymmetricMatrix3& m) {
  Eigen::Matrix3d e;
  e << m.xx, m.xy, m.xz, m.xy, m.yy, m.yz, m.xz, m.yz, m.zz;
  return e;
}

double max_difference(const SymmetricMatrix3& a, const SymmetricMatrix3& b) {
  return std::max({std::fabs(a.xx - b.xx), std::fabs(a.xy - b.xy), std::fabs(a.xz - b.xz), std::fabs(a.yy - b.yy),
                   std::fabs(a.yz - b.yz), std::fabs(a.zz - b.zz)});
}
double largest_entry(const SymmetricMatrix3& a) {
  return std::max({std::fabs(a.xx), std::fabs(a.xy), std::fabs(a.xz), std::fabs(a.yy), std::fabs(a.yz), std::fabs(a.zz)});
}

TEST(MetricOperations, EigenDecompositionReconstructsTheMatrix) {
  std::mt19937 random(1);
  for (int trial = 0; trial < 200; ++trial) {
    const SymmetricMatrix3 m = random_metric(random);
    const SymmetricEigen e = eigen_decomposition(m);
    EXPECT_LE(e.values[0], e.values[1]);
    EXPECT_LE(e.values[1], e.values[2]);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(norm(e.vectors[i]), 1.0, 1e-12);
      for (int j = i + 1; j < 3; ++j) EXPECT_NEAR(dot(e.vectors[i], e.vectors[j]), 0.0, 1e-12);
      // M v = λ v
      EXPECT_LT(norm(m * e.vectors[i] - e.vectors[i] * e.values[i]), 1e-10 * e.values[2]);
    }
    EXPECT_LT(max_difference(compose_symmetric(e.values, e.vectors), m), 1e-10 * largest_entry(m));
  }
  // Repeated eigenvalues (an isotropic metric) still give an orthonormal basis.
  const SymmetricEigen iso = eigen_decomposition(SymmetricMatrix3::isotropic(2.0));
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(iso.values[i], 0.25);
  EXPECT_NEAR(std::fabs(dot(cross(iso.vectors[0], iso.vectors[1]), iso.vectors[2])), 1.0, 1e-12);
}

TEST(MetricOperations, FrameSizesAreTheDirectionalSizes) {
  const Vector3 t1 = normalized(Vector3{1, 1, 0}), t2 = normalized(Vector3{-1, 1, 0}), n{0, 0, 1};
  const SymmetricMatrix3 m = metric_from_sizes(t1, t2, n, 0.5, 2.0, 3.0);
  EXPECT_NEAR(directional_size(m, t1), 0.5, 1e-12);
  EXPECT_NEAR(directional_size(m, t2), 2.0, 1e-12);
  EXPECT_NEAR(directional_size(m, n), 3.0, 1e-12);
  const auto range = size_range(m);
  EXPECT_NEAR(range[0], 0.5, 1e-12);
  EXPECT_NEAR(range[1], 3.0, 1e-12);
}

TEST(MetricOperations, IntersectionIsContainedInBothAndIsTheSmallestSuch) {
  std::mt19937 random(2);
  for (int trial = 0; trial < 300; ++trial) {
    const SymmetricMatrix3 m1 = random_metric(random), m2 = random_metric(random);
    const SymmetricMatrix3 both = intersect_metrics(m1, m2);
    // Its unit ball lies in both unit balls: every direction is at least as long in it.
    for (int k = 0; k < 50; ++k) {
      const Vector3 v = random_unit(random);
      const double in_both = both.quadratic_form(v);
      EXPECT_GE(in_both, m1.quadratic_form(v) * (1 - 1e-9));
      EXPECT_GE(in_both, m2.quadratic_form(v) * (1 - 1e-9));
    }
    // Along the simultaneous-reduction basis (the generalised eigenvectors of M2 p = μ M1 p,
    // solved here by Eigen, independently) it is exactly the larger of the two: no bigger than needed.
    const Eigen::Matrix3d a = to_eigen(m2), b = to_eigen(m1);
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix3d> reduction(a, b);
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d p = reduction.eigenvectors().col(i);
      const Vector3 v{p[0], p[1], p[2]};
      const double larger = std::max(m1.quadratic_form(v), m2.quadratic_form(v));
      EXPECT_NEAR(both.quadratic_form(v), larger, 1e-8 * larger);
    }
    EXPECT_LT(max_difference(both, intersect_metrics(m2, m1)), 1e-8 * largest_entry(both));
  }
  // Nested metrics: the intersection is the larger one; equal metrics give themselves.
  const SymmetricMatrix3 small = SymmetricMatrix3::isotropic(0.5), big = SymmetricMatrix3::isotropic(2.0);
  EXPECT_LT(max_difference(intersect_metrics(small, big), small), 1e-12);
  EXPECT_LT(max_difference(intersect_metrics(big, small), small), 1e-12);
  std::mt19937 again(3);
  const SymmetricMatrix3 m = random_metric(again);
  EXPECT_LT(max_difference(intersect_metrics(m, m), m), 1e-9 * largest_entry(m));
  // Two crossing anisotropic metrics in the plane: the result takes the small size of each.
  const Vector3 x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
  const SymmetricMatrix3 thin_x = metric_from_sizes(x, y, z, 0.1, 1.0, 1.0), thin_y = metric_from_sizes(x, y, z, 1.0, 0.1, 1.0);
  const SymmetricMatrix3 cross_metric = intersect_metrics(thin_x, thin_y);
  EXPECT_NEAR(directional_size(cross_metric, x), 0.1, 1e-12);
  EXPECT_NEAR(directional_size(cross_metric, y), 0.1, 1e-12);
  EXPECT_NEAR(directional_size(cross_metric, z), 1.0, 1e-12);
}

TEST(MetricOperations, InterpolationIsSizeLinear) {
  std::mt19937 random(4);
  // Equal metrics: the interpolation is that metric at every t.
  for (int trial = 0; trial < 20; ++trial) {
    const SymmetricMatrix3 m = random_metric(random);
    for (double t : {0.0, 0.3, 0.5, 1.0}) {
      const SymmetricMatrix3 interpolated = interpolate_size_tensors(metric_power(m, -0.5), metric_power(m, -0.5), t);
      EXPECT_LT(max_difference(interpolated, m), 1e-9 * largest_entry(m));
    }
  }
  // End points are the end metrics.
  const SymmetricMatrix3 a = random_metric(random), b = random_metric(random);
  EXPECT_LT(max_difference(interpolate_metric(a, b, 0.0), a), 1e-9 * largest_entry(a));
  EXPECT_LT(max_difference(interpolate_metric(a, b, 1.0), b), 1e-9 * largest_entry(b));
  // Isotropic sizes 1 and 3: the size at t is 1 + 2t (linear in size, not in the metric).
  for (double t : {0.25, 0.5, 0.75}) {
    const SymmetricMatrix3 m = interpolate_metric(SymmetricMatrix3::isotropic(1.0), SymmetricMatrix3::isotropic(3.0), t);
    EXPECT_NEAR(directional_size(m, {1, 0, 0}), 1.0 + 2.0 * t, 1e-12);
    EXPECT_NEAR(directional_size(m, normalized(Vector3{1, 2, 3})), 1.0 + 2.0 * t, 1e-12);
  }
  // Same frame, different sizes: each axis interpolates its own size linearly.
  const Vector3 x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
  const SymmetricMatrix3 m = interpolate_metric(metric_from_sizes(x, y, z, 1, 4, 2), metric_from_sizes(x, y, z, 3, 2, 2), 0.5);
  EXPECT_NEAR(directional_size(m, x), 2.0, 1e-12);
  EXPECT_NEAR(directional_size(m, y), 3.0, 1e-12);
  EXPECT_NEAR(directional_size(m, z), 2.0, 1e-12);
}

TEST(MetricOperations, EdgeLengths) {
  const Vector3 origin{0, 0, 0}, unit_x{1, 0, 0};
  const SymmetricMatrix3 identity = SymmetricMatrix3::identity();
  EXPECT_DOUBLE_EQ(edge_length(origin, unit_x, identity, identity), 1.0);
  EXPECT_DOUBLE_EQ(edge_length_quadrature(origin, unit_x, identity, identity), 1.0);
  // Constant size h: length L/h.
  EXPECT_NEAR(edge_length({1, 2, 3}, {1, 2, 7}, SymmetricMatrix3::isotropic(0.5), SymmetricMatrix3::isotropic(0.5)), 8.0, 1e-12);
  // Size varying linearly from h_A to h_B along an edge of length L: ∫ L/h(t) dt = L ln(h_B/h_A)/(h_B − h_A).
  for (const auto& [size_a, size_b] : {std::pair{0.1, 1.0}, std::pair{2.0, 0.5}, std::pair{1.0, 1.001}}) {
    const Vector3 a{0.3, -1.0, 2.0}, b{1.3, 1.0, 4.0};
    const double length = distance(a, b);
    const double analytic = std::fabs(size_b - size_a) < 1e-12 ? length / size_a : length * std::log(size_b / size_a) / (size_b - size_a);
    const SymmetricMatrix3 ma = SymmetricMatrix3::isotropic(size_a), mb = SymmetricMatrix3::isotropic(size_b);
    EXPECT_NEAR(edge_length(a, b, ma, mb), analytic, 1e-9 * analytic);
    // 5-point Gauss: relative error below 0.3% even for a tenfold size change.
    EXPECT_NEAR(edge_length_quadrature(a, b, ma, mb), analytic, 3e-3 * analytic);
    // Not just the end points: their mean is measurably off for a tenfold change.
    if (size_b / size_a > 5) {
      EXPECT_GT(std::fabs(0.5 * (length / size_a + length / size_b) - analytic), 0.1 * analytic);
    }
  }
  // Anisotropic, same frame, edge along a common axis: the size along it is linear, so the
  // closed form and the quadrature agree.
  const Vector3 x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
  const SymmetricMatrix3 ma = metric_from_sizes(x, y, z, 0.2, 1.0, 1.0), mb = metric_from_sizes(x, y, z, 0.8, 0.5, 1.0);
  const Vector3 a{0, 0, 0}, b{1.5, 0, 0};
  EXPECT_NEAR(edge_length(a, b, ma, mb), edge_length_quadrature(a, b, ma, mb), 3e-3 * edge_length_quadrature(a, b, ma, mb));
}

TEST(MetricOperations, TriangleQuality) {
  const double s3 = std::sqrt(3.0);
  const Vector3 p0{0, 0, 0}, p1{1, 0, 0}, p2{0.5, s3 / 2, 0};
  const SymmetricMatrix3 identity = SymmetricMatrix3::identity();
  EXPECT_NEAR(triangle_quality(p0, p1, p2, identity, identity, identity), 1.0, 1e-12);
  // The same triangle squashed by 4 along y is equilateral in the metric that stretches y by 4.
  const Vector3 q2{0.5, s3 / 8, 0};
  const SymmetricMatrix3 stretch = metric_from_sizes({1, 0, 0}, {0, 1, 0}, {0, 0, 1}, 1.0, 0.25, 1.0);
  EXPECT_NEAR(triangle_quality_in_metric(p0, p1, q2, stretch), 1.0, 1e-12);
  EXPECT_LT(triangle_quality_in_metric(p0, p1, q2, identity), 0.5);
  // The minimum over the vertex metrics.
  EXPECT_NEAR(triangle_quality(p0, p1, q2, stretch, stretch, identity), triangle_quality_in_metric(p0, p1, q2, identity), 1e-12);
  // Flat: zero.
  EXPECT_NEAR(triangle_quality_in_metric(p0, p1, {2, 0, 0}, identity), 0.0, 1e-12);
}

}  // namespace
}  // namespace anatomesh
