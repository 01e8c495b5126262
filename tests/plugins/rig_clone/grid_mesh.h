// A planar test mesh: cells by cells squares of side cell_size on z = 0 from
// the origin, each split in two along alternating diagonals, counter-clockwise
// seen from +z. Vertex (x, y) is y * (cells + 1) + x.
#pragma once

#include <Eigen/Core>

namespace rigcook::clone {

inline void GridMesh(int cells, double cell_size, Eigen::MatrixXd* V, Eigen::MatrixXi* F) {
  const int n = cells;
  V->resize((n + 1) * (n + 1), 3);
  for (int y = 0; y <= n; ++y) {
    for (int x = 0; x <= n; ++x) V->row(y * (n + 1) + x) << x * cell_size, y * cell_size, 0;
  }
  F->resize(2 * n * n, 3);
  int f = 0;
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const int a = y * (n + 1) + x, b = a + 1, c = a + n + 1, d = c + 1;
      if ((x + y) % 2 == 0) {
        F->row(f++) << a, b, d;
        F->row(f++) << a, d, c;
      } else {
        F->row(f++) << a, b, c;
        F->row(f++) << b, d, c;
      }
    }
  }
}

}  // namespace rigcook::clone
