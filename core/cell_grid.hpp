#pragma once
// The cell of a point in a regular grid, the 3 x 3 x 3 block of cells around a cell, with
// periodic wrap where the box is periodic (and the axis has at least three cells, so no neighbour
// is visited twice), and the minimum image of a separation in a periodic box.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace roughgas {

// The periodic image of the separation dr nearest to zero, in a box of edges `box`.
inline void minimum_image(Eigen::Vector3d& dr, const Eigen::Vector3d& box) {
  for (int a = 0; a < 3; ++a) dr[a] -= box[a] * std::round(dr[a] / box[a]);
}

// The cell of point p in a grid of `cells` cells of edges `size` (a box from the origin); points
// beyond the box fall in its edge cells, and so does a non-finite point (a state the watchdogs
// stop), without a conversion to int out of its range.
inline Eigen::Vector3i cell_of(const Eigen::Vector3d& p, const Eigen::Vector3i& cells, const Eigen::Vector3d& size) {
  Eigen::Vector3i c;
  for (int a = 0; a < 3; ++a) {
    const double q = p[a] / size[a];
    c[a] = q >= 1.0 ? static_cast<int>(std::min(q, cells[a] - 1.0)) : 0;
  }
  return c;
}

inline int cell_linear_index(const Eigen::Vector3i& c, const Eigen::Vector3i& cells) {
  return (c[2] * cells[1] + c[1]) * cells[0] + c[0];
}

// Calls visit(linear index of the neighbour cell) for each cell of the block.
template <class Visit>
void for_each_neighbour_cell(const Eigen::Vector3i& c, const Eigen::Vector3i& cells, bool periodic, Visit&& visit) {
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        Eigen::Vector3i nc = c + Eigen::Vector3i(dx, dy, dz);
        bool inside = true;
        for (int a = 0; a < 3; ++a)
          if (nc[a] < 0 || nc[a] >= cells[a]) {
            if (!periodic || cells[a] < 3) inside = false;
            nc[a] = (nc[a] + cells[a]) % cells[a];
          }
        if (inside) visit(cell_linear_index(nc, cells));
      }
}

}  // namespace roughgas
