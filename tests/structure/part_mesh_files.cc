// A part read from a mesh file is the same body as the one generated: a 1 x 0.5 x 0.25 box with
// 2 x 2 x 1 hexahedra is written as Gmsh (.msh) and UCD (.ucd) with its boundary ids, read back
// as a Q1 part and as a P2 part (split into tetrahedra). Expected, by construction of the box:
// volume 0.125 and boundary ids 0-5 with face areas 0.125 (x faces), 0.25 (y), 0.5 (z).
#include <valsalva/base/mesh.h>
#include <valsalva/base/parameters.h>
#include <valsalva/structure/part.h>

#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_out.h>

#include "../tests.h"

#include <map>

using namespace dealii;
using namespace valsalva;
using namespace valsalva::structure;
using testing::check_range;
using testing::out;

int main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  if (testing::is_root())
    {
      Triangulation<3> box;
      GridGenerator::subdivided_hyper_rectangle(box, {2, 2, 1}, Point<3>(0, 0, 0), Point<3>(1, 0.5, 0.25), true);
      for (const auto &cell : box.active_cell_iterators())
        cell->set_material_id(0);
      GridOut grid_out;
      GridOutFlags::Ucd ucd_flags(false, /*write_faces=*/true);
      grid_out.set_flags(ucd_flags);
      grid_out.set_flags(GridOutFlags::Msh(/*write_faces=*/true));
      std::ofstream msh("box.msh"), ucd("box.ucd");
      grid_out.write_msh(box, msh);
      grid_out.write_ucd(box, ucd);
    }
  MPI_Barrier(MPI_COMM_WORLD);
  for (const std::string file : {"box.msh", "box.ucd"})
    for (const std::string element : {"Q1", "P2"})
      {
        PartDiscretisation d;
        d.element        = element;
        d.mesh.source    = "file";
        d.mesh.file_name = file;
        const Part<3> part("box", d, MPI_COMM_WORLD);
        out() << file << ", " << element << ": boundary ids " << format_boundary_ids(collect_boundary_ids(part.triangulation()))
              << std::endl;
        check_range("  volume", part.reference_volume(), 0.125 - 1e-12, 0.125 + 1e-12);
        FEFaceValues<3>          face_values(part.mapping(), part.fe(), part.face_quadrature(), update_JxW_values);
        std::map<unsigned int, double> area;
        for (const auto &cell : part.dof_handler().active_cell_iterators())
          if (cell->is_locally_owned())
            for (const unsigned int f : cell->face_indices())
              if (cell->face(f)->at_boundary())
                {
                  face_values.reinit(cell, f);
                  for (const double w : face_values.get_JxW_values())
                    area[cell->face(f)->boundary_id()] += w;
                }
        const double expected[6] = {0.125, 0.125, 0.25, 0.25, 0.5, 0.5};
        double       worst       = 0;
        for (unsigned int id = 0; id < 6; ++id)
          worst = std::max(worst, std::abs(Utilities::MPI::sum(area[id], MPI_COMM_WORLD) - expected[id]));
        check_range("  max face area error per boundary id", worst, 0, 1e-12);
      }
}
