#include "latdem/springs/triangle_springs.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace latdem {

TriangleEdgeStiffness triangle_edge_stiffness(Vec2 p0, Vec2 p1, Vec2 p2, const Material& material) {
  const Vec2 corner[3] = {p0, p1, p2};
  const double area = 0.5 * std::abs(cross(p1 - p0, p2 - p0));
  const ElasticityMatrix2D d = elasticity_matrix(material);
  Eigen::Matrix3d D;
  D << d.d11, d.d12, 0.0, d.d12, d.d11, 0.0, 0.0, 0.0, d.d33;
  Eigen::Matrix3d T;
  Eigen::Vector3d length;
  for (int k = 0; k < 3; ++k) {
    const Vec2 edge = corner[(k + 1) % 3] - corner[k];
    length[k] = norm(edge);
    const Vec2 n = (1.0 / length[k]) * edge;
    T.row(k) << n.x * n.x, n.y * n.y, n.x * n.y;
  }
  const Eigen::Matrix3d T_inverse = T.inverse();
  const Eigen::Matrix3d scale = length.cwiseInverse().asDiagonal();
  const Eigen::Matrix3d M = scale * T_inverse.transpose() * (area * material.thickness * D) * T_inverse * scale;
  TriangleEdgeStiffness out;
  for (int k = 0; k < 3; ++k) {
    out.spring[static_cast<std::size_t>(k)] = M(k, k);
    // Symmetric in exact arithmetic; the mean keeps the law's energy exactly symmetric.
    out.coupling[static_cast<std::size_t>(k)] = 0.5 * (M(k, (k + 1) % 3) + M((k + 1) % 3, k));
  }
  return out;
}

std::array<double, 9> strain_of_edge_elongations(const std::array<Vec2, 3>& n, const std::array<double, 3>& L) {
  Eigen::Matrix3d T;
  for (int k = 0; k < 3; ++k) {
    const Vec2 d = n[static_cast<std::size_t>(k)];
    T.row(k) << d.x * d.x, d.y * d.y, d.x * d.y;
  }
  Eigen::Matrix3d B = T.inverse();
  for (int k = 0; k < 3; ++k) B.col(k) /= L[static_cast<std::size_t>(k)];
  std::array<double, 9> out;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) out[static_cast<std::size_t>(3 * r + k)] = B(r, k);
  return out;
}

}  // namespace latdem
