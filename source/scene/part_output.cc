#include <valsalva/scene/part_output.h>

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_dgq.h>
#include <deal.II/fe/fe_simplex_p.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/numerics/data_out.h>

namespace valsalva
{
  using namespace dealii;

  template <int dim>
  void write_part_fields(const structure::Part<dim> &part, const structure::FibreField<dim> &fibres,
                         const structure::CellQuantities &cells, const std::string &directory,
                         const unsigned int step, const double time, const bool with_velocity,
                         io::PvdRecord &record)
  {
    DataOut<dim> data_out;
    std::vector<std::string> names(dim, "displacement");
    std::vector<DataComponentInterpretation::DataComponentInterpretation> vector_parts(
      dim, DataComponentInterpretation::component_is_part_of_vector);
    data_out.add_data_vector(part.dof_handler(), part.displacement(), names, vector_parts);
    if (with_velocity)
      data_out.add_data_vector(part.dof_handler(), part.velocity(), std::vector<std::string>(dim, "velocity"),
                               vector_parts);

    // Cell data: scalars as cell vectors, the fibre frame as a piecewise-constant vector field.
    Vector<float> material(part.triangulation().n_active_cells()), subdomain(material.size());
    std::unique_ptr<FiniteElement<dim>> dg0;
    if (part.discretisation().simplex())
      dg0 = std::make_unique<FE_SimplexDGP<dim>>(0);
    else
      dg0 = std::make_unique<FE_DGQ<dim>>(0);
    const FESystem<dim> frame_fe(*dg0, 9);
    DoFHandler<dim>     frame_dofs(part.triangulation());
    frame_dofs.distribute_dofs(frame_fe);
    Vector<double> frame_values(frame_dofs.n_dofs());
    std::vector<types::global_dof_index> indices(frame_fe.n_dofs_per_cell());
    for (const auto &cell : frame_dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const unsigned int i = cell->active_cell_index();
          material(i)          = cell->material_id();
          subdomain(i)         = cell->subdomain_id();
          if (!fibres.defined())
            continue;
          const auto frame = fibres.cell_average(i);
          cell->get_dof_indices(indices);
          for (unsigned int c = 0; c < 3; ++c)
            {
              frame_values[indices[c]]     = frame.v1[c];
              frame_values[indices[3 + c]] = frame.v2[c];
              frame_values[indices[6 + c]] = frame.v3[c];
            }
        }
    data_out.add_data_vector(cells.jacobian, "J", DataOut<dim>::type_cell_data);
    data_out.add_data_vector(cells.von_mises_kPa, "von_Mises_kPa", DataOut<dim>::type_cell_data);
    data_out.add_data_vector(material, "material_id", DataOut<dim>::type_cell_data);
    data_out.add_data_vector(subdomain, "subdomain", DataOut<dim>::type_cell_data);
    if (fibres.defined())
      {
        data_out.add_data_vector(cells.fibre_stretch, "fibre_stretch", DataOut<dim>::type_cell_data);
        std::vector<std::string> frame_names;
        for (const char *v : {"fibre_v1", "fibre_v2", "fibre_v3"})
          frame_names.insert(frame_names.end(), 3, v);
        std::vector<DataComponentInterpretation::DataComponentInterpretation> frame_parts(
          9, DataComponentInterpretation::component_is_part_of_vector);
        data_out.add_data_vector(frame_dofs, frame_values, frame_names, frame_parts);
      }
    // Hexahedra of degree 2 are subdivided to show the quadratic field; simplices at their vertices.
    data_out.build_patches(part.mapping(), part.discretisation().simplex() ? 1 : part.discretisation().degree());
    const std::string piece = data_out.write_vtu_with_pvtu_record(directory + "/", part.name(), step, part.comm(), 4);
    record.add(time, piece);
  }

  template void write_part_fields(const structure::Part<2> &, const structure::FibreField<2> &,
                                  const structure::CellQuantities &, const std::string &, const unsigned int,
                                  const double, const bool, io::PvdRecord &);
  template void write_part_fields(const structure::Part<3> &, const structure::FibreField<3> &,
                                  const structure::CellQuantities &, const std::string &, const unsigned int,
                                  const double, const bool, io::PvdRecord &);
} // namespace valsalva
