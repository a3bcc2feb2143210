#include "latdem_fem/linear_triangle.hpp"

#include <stdexcept>

namespace latdem::fem {

Eigen::Matrix3d voigt_elasticity(const ElasticityMatrix2D& d) {
  Eigen::Matrix3d D;
  D << d.d11, d.d12, 0.0,  //
      d.d12, d.d11, 0.0,   //
      0.0, 0.0, d.d33;
  return D;
}

LinearTriangle LinearTriangle::from_nodes(Vec2 x0, Vec2 x1, Vec2 x2) {
  // Twice the signed area: positive for counter-clockwise nodes.
  const double twice_area = cross(x1 - x0, x2 - x0);
  if (!(twice_area > 0.0)) {
    throw std::invalid_argument("linear triangle needs three counter-clockwise, non-collinear nodes");
  }
  const std::array<Vec2, 3> x = {x0, x1, x2};
  LinearTriangle t;
  t.area = 0.5 * twice_area;
  for (int a = 0; a < 3; ++a) {
    const Vec2 xb = x[static_cast<std::size_t>((a + 1) % 3)];
    const Vec2 xc = x[static_cast<std::size_t>((a + 2) % 3)];
    // grad N_a is normal to the opposite edge b-c, pointing at node a, of
    // length 1 / (height over that edge): (y_b - y_c, x_c - x_b) / 2A.
    t.shape_gradient[static_cast<std::size_t>(a)] = {(xb.y - xc.y) / twice_area, (xc.x - xb.x) / twice_area};
  }
  return t;
}

StrainDisplacement LinearTriangle::strain_displacement() const {
  StrainDisplacement B = StrainDisplacement::Zero();
  for (int a = 0; a < 3; ++a) {
    const Vec2 g = shape_gradient[static_cast<std::size_t>(a)];
    B(0, 2 * a) = g.x;
    B(1, 2 * a + 1) = g.y;
    B(2, 2 * a) = g.y;
    B(2, 2 * a + 1) = g.x;
  }
  return B;
}

ElementMatrix LinearTriangle::element_stiffness(const Eigen::Matrix3d& D, double thickness) const {
  const StrainDisplacement B = strain_displacement();
  return (area * thickness) * (B.transpose() * D * B);
}

}  // namespace latdem::fem
