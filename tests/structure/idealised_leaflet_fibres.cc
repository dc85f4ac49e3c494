// The idealised leaflet and its rule-based fibres (P2 tetrahedra from the hexahedral generator).
// Expected values and their reasons:
//  - every reference Jacobian is positive (a valid mesh) and every boundary id 1-5 is present;
//  - the attachment face's area converges to the attachment curve's length times the thickness
//    (the curve integrated here independently of the mesh) at the second order of its polygonal
//    approximation: the error falls by 4 (within [3.5, 4.5]) when the cells across double;
//  - the fibre frame is orthonormal and right-handed at every quadrature point (to round-off),
//    by construction v1 = grad u x grad v / |.|, v3 = grad v / |.|, v2 = v3 x v1;
//  - the geometry is mirror-symmetric about y = 0 (s -> -s), so the volume-averaged mean fibre
//    direction v1 must be parallel to the commissure-commissure chord (along y): the angle
//    between them below 1 degree.
#include <valsalva/base/mesh.h>
#include <valsalva/base/parameters.h>
#include <valsalva/structure/fibres.h>
#include <valsalva/structure/idealised_leaflet.h>
#include <valsalva/structure/part.h>

#include <deal.II/fe/fe_values.h>

#include "../tests.h"

using namespace dealii;
using namespace valsalva;
using namespace valsalva::structure;
using testing::check_range;
using testing::out;

namespace
{
  PartDiscretisation leaflet(const std::string &element, const std::string &cells)
  {
    return PartDiscretisation::generated(element, "idealised_leaflet", "1.2 : 1.4 : 0.25 : 0.05 : 57 : " + cells);
  }

  double attachment_area(const Part<3> &part)
  {
    FEFaceValues<3> face_values(part.mapping(), part.fe(), part.face_quadrature(), update_JxW_values);
    double          area = 0;
    for (const auto &cell : part.dof_handler().active_cell_iterators())
      if (cell->is_locally_owned())
        for (const unsigned int f : cell->face_indices())
          if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == 1)
            {
              face_values.reinit(cell, f);
              for (const double w : face_values.get_JxW_values())
                area += w;
            }
    return Utilities::MPI::sum(area, MPI_COMM_WORLD);
  }
} // namespace

int main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const IdealisedLeafletGeometry   geometry; // the defaults: R 1.2, H 1.4, thickness 0.05

  double length = 0;
  const unsigned int n = 20000;
  for (unsigned int i = 0; i < n; ++i)
    length += geometry.mid_surface(-1 + 2.0 * (i + 1) / n, 0).distance(geometry.mid_surface(-1 + 2.0 * i / n, 0));
  const double exact  = length * geometry.thickness;
  const double coarse = std::abs(attachment_area(Part<3>("leaflet", leaflet("Q1", "24, 8, 1"), MPI_COMM_WORLD)) - exact);
  const double fine   = std::abs(attachment_area(Part<3>("leaflet", leaflet("Q1", "48, 8, 1"), MPI_COMM_WORLD)) - exact);
  std::cerr << "attachment area relative errors " << coarse / exact << " " << fine / exact << std::endl;
  check_range("attachment area error ratio, 24 -> 48 cells across", coarse / fine, 3.5, 4.5);
  for (const std::string element : {"Q2", "P2"})
    {
      const Part<3> part("leaflet", leaflet(element, "12, 8, 2"), MPI_COMM_WORLD);
      out() << element << ":" << std::endl;

      FEValues<3> fe_values(part.mapping(), part.fe(), part.quadrature(), update_JxW_values);
      double      min_jxw = 1e300;
      for (const auto &cell : part.dof_handler().active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe_values.reinit(cell);
            for (const double w : fe_values.get_JxW_values())
              min_jxw = std::min(min_jxw, w);
          }
      min_jxw = Utilities::MPI::min(min_jxw, MPI_COMM_WORLD);
      out() << "  all reference Jacobians positive: " << (min_jxw > 0 ? "yes" : "NO") << std::endl;
      std::cerr << element << " min JxW " << min_jxw << std::endl;
      const auto ids = collect_boundary_ids(part.triangulation());
      out() << "  boundary ids: " << format_boundary_ids(ids) << std::endl;

      const FibreParameters fp = FibreParameters::idealised_leaflet();
      const FibreField<3> fibres(part, fp);
      const auto         &frames = fibres.frames(part.quadrature());
      double              orthonormality = 0;
      Tensor<1, 3>        mean;
      for (const auto &cell : part.dof_handler().active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe_values.reinit(cell);
            for (unsigned int q = 0; q < fe_values.n_quadrature_points; ++q)
              {
                const FibreFrame &f = frames[cell->active_cell_index()][q];
                for (const double e : {f.v1.norm() - 1, f.v2.norm() - 1, f.v3.norm() - 1, f.v1 * f.v2, f.v2 * f.v3,
                                       f.v1 * f.v3, (cross_product_3d(f.v1, f.v2) - f.v3).norm()})
                  orthonormality = std::max(orthonormality, std::abs(e));
                mean += f.v1 * fe_values.JxW(q);
              }
          }
      orthonormality = Utilities::MPI::max(orthonormality, MPI_COMM_WORLD);
      for (unsigned int c = 0; c < 3; ++c)
        mean[c] = Utilities::MPI::sum(mean[c], MPI_COMM_WORLD);
      out() << "  frame orthonormal and right-handed (max deviation < 1e-12): " << (orthonormality < 1e-12 ? "yes" : "NO")
            << std::endl;
      const Tensor<1, 3> chord = geometry.commissure(+1) - geometry.commissure(-1);
      const double       angle = std::acos(std::abs(mean * chord) / mean.norm() / chord.norm()) * 180 / numbers::PI;
      check_range("  angle between mean fibre and commissure chord (degrees)", angle, 0, 1);
    }
}
