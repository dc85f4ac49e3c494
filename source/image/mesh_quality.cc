#include <valsalva/image/mesh_quality.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace valsalva::image
{
  using namespace dealii;

  MeshQuality hexahedral_quality(const Triangulation<3> &tria)
  {
    MeshQuality q;
    for (const auto &cell : tria.active_cell_iterators())
      {
        double worst = 1;
        for (unsigned int v = 0; v < 8; ++v)
          {
            Tensor<1, 3> e[3];
            for (unsigned int d = 0; d < 3; ++d)
              {
                // The edge toward the neighbour in direction d, pointing along +d.
                const unsigned int w = v ^ (1u << d);
                e[d]                 = ((v >> d) & 1 ? -1.0 : 1.0) * (cell->vertex(w) - cell->vertex(v));
              }
            const double det = e[0] * cross_product_3d(e[1], e[2]);
            worst            = std::min(worst, det / (e[0].norm() * e[1].norm() * e[2].norm()));
          }
        if (worst < q.min_scaled_jacobian)
          {
            q.min_scaled_jacobian = worst;
            q.worst_cell_centre   = cell->center();
          }
        q.inverted_cells += worst <= 0;
      }
    return q;
  }

  TetrahedralQuality tetrahedral_quality(const Triangulation<3> &tria)
  {
    TetrahedralQuality  q;
    std::vector<double> all;
    for (const auto &cell : tria.active_cell_iterators())
      {
        AssertThrow(cell->n_vertices() == 4, ExcMessage("tetrahedral_quality(): the mesh has a cell that is not a tetrahedron"));
        const Tensor<1, 3> a = cell->vertex(1) - cell->vertex(0), b = cell->vertex(2) - cell->vertex(0),
                           c = cell->vertex(3) - cell->vertex(0);
        const double volume = a * cross_product_3d(b, c) / 6;
        double       sum_l2 = 0;
        for (unsigned int i = 0; i < 4; ++i)
          for (unsigned int j = i + 1; j < 4; ++j)
            sum_l2 += (cell->vertex(i) - cell->vertex(j)).norm_square();
        const double l_rms   = std::sqrt(sum_l2 / 6);
        const double quality = 6 * std::sqrt(2.0) * std::abs(volume) / (l_rms * l_rms * l_rms);
        all.push_back(quality);
        q.inverted_cells += volume <= 0;
        q.slivers += quality < TetrahedralQuality::sliver_threshold;
        if (quality < q.min_volume_quality)
          {
            q.min_volume_quality = quality;
            q.worst_cell_centre  = cell->center();
          }
      }
    if (!all.empty())
      {
        std::nth_element(all.begin(), all.begin() + all.size() / 2, all.end());
        q.median_volume_quality = all[all.size() / 2];
      }
    return q;
  }
} // namespace valsalva::image
