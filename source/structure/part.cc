#include <valsalva/base/exceptions.h>
#include <valsalva/structure/idealised_leaflet.h>
#include <valsalva/structure/part.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_simplex_p.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_fe.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/numerics/vector_tools.h>

namespace valsalva::structure
{
  using namespace dealii;

  void PartDiscretisation::declare_parameters(ParameterHandler &prm)
  {
    prm.declare_entry("Element",
                      "Q1",
                      Patterns::Selection("Q1|Q2|P1|P2"),
                      "Q1 or Q2 on hexahedra, P1 or P2 on tetrahedra (a hexahedral mesh is split "
                      "into tetrahedra, boundary and material ids kept).");
    prm.declare_entry("Quadrature points",
                      "0",
                      Patterns::Integer(0, 10),
                      "Gauss points per direction (hexahedra) or the Gauss-simplex rule's points "
                      "per direction (tetrahedra); 0 chooses degree + 1. The volumetric penalty uses "
                      "one point fewer (selective reduced integration).");
    prm.enter_subsection("Mesh");
    MeshParameters::declare_parameters(prm);
    prm.leave_subsection();
  }

  void PartDiscretisation::parse_parameters(ParameterHandler &prm, const std::string &path)
  {
    element           = prm.get("Element");
    quadrature_points = prm.get_integer("Quadrature points");
    prm.enter_subsection("Mesh");
    mesh.parse_parameters(prm, path + "/Mesh");
    prm.leave_subsection();
  }

  namespace
  {
    /// The part's mesh: MeshParameters, plus the generator "idealised_leaflet" (3d only).
    template <int dim>
    void create_part_mesh(Triangulation<dim> &tria, const MeshParameters &mesh)
    {
      if (mesh.source == "generator" && mesh.generator_name == "idealised_leaflet")
        {
          AssertThrow(dim == 3, ExcInvalidEntry(mesh.path + "/Generator", mesh.generator_name, "the idealised leaflet is a 3d part"));
          if constexpr (dim == 3)
            {
              make_idealised_leaflet(tria, IdealisedLeafletGeometry::parse(mesh.path + "/Generator arguments",
                                                                           mesh.generator_arguments));
              tria.refine_global(mesh.global_refinements);
            }
        }
      else
        create_mesh(tria, mesh);
    }
  } // namespace

  PartDiscretisation PartDiscretisation::generated(const std::string &element, const std::string &generator,
                                                  const std::string &arguments, const unsigned int refinements)
  {
    PartDiscretisation d;
    d.element                  = element;
    d.mesh.source              = "generator";
    d.mesh.generator_name      = generator;
    d.mesh.generator_arguments = arguments;
    d.mesh.global_refinements  = refinements;
    return d;
  }

  template <int dim>
  Part<dim>::Part(const std::string &name, const PartDiscretisation &d, MPI_Comm comm)
    : name_(name)
    , discretisation_(d)
    , comm_(comm)
    , triangulation_(comm, Triangulation<dim>::none, /*allow_artificial_cells=*/false,
                     parallel::shared::Triangulation<dim>::partition_metis)
    , dof_handler_(triangulation_)
  {
    const unsigned int degree = d.degree();
    const unsigned int points = d.quadrature_points == 0 ? degree + 1 : d.quadrature_points;
    if (d.simplex())
      {
        Triangulation<dim> hexes;
        create_part_mesh(hexes, d.mesh);
        if (hexes.all_reference_cells_are_hyper_cube())
          GridGenerator::convert_hypercube_to_simplex_mesh(hexes, triangulation_);
        else
          triangulation_.copy_triangulation(hexes);
        AssertThrow(triangulation_.all_reference_cells_are_simplex(),
                    ExcInvalidEntry(d.mesh.path, d.mesh.source, "P elements need a tetrahedral (or hexahedral) mesh, not a mixed one"));
        fe_                 = std::make_unique<FESystem<dim>>(FE_SimplexP<dim>(degree), dim);
        mapping_            = std::make_unique<MappingFE<dim>>(FE_SimplexP<dim>(1));
        quadrature_         = QGaussSimplex<dim>(points);
        reduced_quadrature_ = QGaussSimplex<dim>(std::max(1u, points - 1));
        face_quadrature_    = QGaussSimplex<dim - 1>(points);
      }
    else
      {
        create_part_mesh(triangulation_, d.mesh);
        AssertThrow(triangulation_.all_reference_cells_are_hyper_cube(),
                    ExcInvalidEntry(d.mesh.path, d.mesh.source, "Q elements need a hexahedral mesh; use P1 or P2 for tetrahedra"));
        fe_                 = std::make_unique<FESystem<dim>>(FE_Q<dim>(degree), dim);
        mapping_            = std::make_unique<MappingQ<dim>>(1);
        quadrature_         = QGauss<dim>(points);
        reduced_quadrature_ = QGauss<dim>(std::max(1u, points - 1));
        face_quadrature_    = QGauss<dim - 1>(points);
      }
    dof_handler_.distribute_dofs(*fe_);
    owned_    = dof_handler_.locally_owned_dofs();
    relevant_ = DoFTools::extract_locally_relevant_dofs(dof_handler_);

    TrilinosWrappers::MPI::Vector X = make_vector();
    VectorTools::interpolate(*mapping_, dof_handler_, Functions::IdentityFunction<dim>(), X);
    reference_positions_ = X;
    displacement_.reinit(owned_, relevant_, comm_);
    velocity_.reinit(owned_, relevant_, comm_);
  }

  template <int dim>
  std::unique_ptr<FiniteElement<dim>> Part<dim>::scalar_fe() const
  {
    if (discretisation_.simplex())
      return std::make_unique<FE_SimplexP<dim>>(discretisation_.degree());
    return std::make_unique<FE_Q<dim>>(discretisation_.degree());
  }

  template <int dim>
  TrilinosWrappers::MPI::Vector Part<dim>::make_vector() const
  {
    return TrilinosWrappers::MPI::Vector(owned_, comm_);
  }

  template <int dim>
  void Part<dim>::set_displacement(const TrilinosWrappers::MPI::Vector &owned_values)
  {
    displacement_ = owned_values;
  }

  template <int dim>
  void Part<dim>::set_velocity(const TrilinosWrappers::MPI::Vector &owned_values)
  {
    velocity_ = owned_values;
  }

  template <int dim>
  TrilinosWrappers::MPI::Vector Part<dim>::current_positions() const
  {
    TrilinosWrappers::MPI::Vector chi = reference_positions_;
    TrilinosWrappers::MPI::Vector d   = make_vector();
    d                                 = displacement_;
    chi += d;
    return chi;
  }

  template <int dim>
  double Part<dim>::reference_volume() const
  {
    FEValues<dim> fe_values(*mapping_, *fe_, quadrature_, update_JxW_values);
    double        volume = 0;
    for (const auto &cell : dof_handler_.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          for (const double w : fe_values.get_JxW_values())
            volume += w;
        }
    return Utilities::MPI::sum(volume, comm_);
  }

  template class Part<2>;
  template class Part<3>;
} // namespace valsalva::structure
