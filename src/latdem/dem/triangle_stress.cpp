#include "latdem/dem/triangle_stress.hpp"

#include <cmath>

namespace latdem {

double TriangleStress::max_principal() const {
  return 0.5 * (xx + yy) + std::sqrt(0.25 * (xx - yy) * (xx - yy) + xy * xy);
}

double TriangleStress::von_mises() const {
  return std::sqrt(xx * xx - xx * yy + yy * yy + 3.0 * xy * xy);
}

std::vector<TriangleStress> triangle_stresses(std::span<const Vec2> X, std::span<const NodeId> triangle_nodes,
                                              std::span<const Vec2> u, const Material& material) {
  const ElasticityMatrix2D d = elasticity_matrix(material);
  std::vector<TriangleStress> out(triangle_nodes.size() / 3);
  for (std::size_t t = 0; t < out.size(); ++t) {
    const NodeId n[3] = {triangle_nodes[3 * t], triangle_nodes[3 * t + 1], triangle_nodes[3 * t + 2]};
    const double twice_area = cross(X[n[1]] - X[n[0]], X[n[2]] - X[n[0]]);
    // grad N_a = (y_b - y_c, x_c - x_b) / 2A for the cycle (a, b, c).
    double exx = 0.0, eyy = 0.0, gxy = 0.0;
    for (int a = 0; a < 3; ++a) {
      const Vec2 pb = X[n[(a + 1) % 3]], pc = X[n[(a + 2) % 3]];
      const double dndx = (pb.y - pc.y) / twice_area, dndy = (pc.x - pb.x) / twice_area;
      exx += dndx * u[n[a]].x;
      eyy += dndy * u[n[a]].y;
      gxy += dndy * u[n[a]].x + dndx * u[n[a]].y;
    }
    out[t] = {d.d11 * exx + d.d12 * eyy, d.d12 * exx + d.d11 * eyy, d.d33 * gxy};
  }
  return out;
}

}  // namespace latdem
