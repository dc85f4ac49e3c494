#pragma once
/**
 * A Lagrangian part: one elastic body on its own mesh (hexahedra with Q1/Q2 or tetrahedra with
 * P1/P2 elements), with a vector-valued FE field of displacements d and velocities U; the
 * current positions are chi = X + d. The mesh is a parallel::shared::Triangulation: every rank
 * holds the (small) Lagrangian mesh, and cells and DoFs are partitioned over the ranks (METIS),
 * so that assembly is distributed and the IB coupling can look up any element on any rank.
 */
#include <valsalva/base/mesh.h>

#include <deal.II/base/index_set.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/distributed/shared_tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/trilinos_vector.h>

#include <memory>
#include <string>

namespace valsalva::structure
{
  struct PartDiscretisation
  {
    std::string    element = "Q1"; ///< Q1, Q2 (hexahedra) or P1, P2 (tetrahedra)
    unsigned int   quadrature_points = 0; ///< Gauss points per direction (0: degree + 1)
    MeshParameters mesh;

    static void declare_parameters(dealii::ParameterHandler &prm);
    void        parse_parameters(dealii::ParameterHandler &prm, const std::string &path);
    /// A discretisation on a deal.II generator mesh (tests, benches and generated scenes).
    static PartDiscretisation generated(const std::string &element, const std::string &generator,
                                        const std::string &arguments, const unsigned int refinements = 0);
    bool        simplex() const { return element[0] == 'P'; }
    unsigned int degree() const { return element[1] - '0'; }
  };

  template <int dim>
  class Part
  {
  public:
    Part(const std::string &name, const PartDiscretisation &discretisation, MPI_Comm comm);

    const std::string                &name() const { return name_; }
    const dealii::Triangulation<dim> &triangulation() const { return triangulation_; }
    const dealii::DoFHandler<dim>    &dof_handler() const { return dof_handler_; }
    const dealii::FiniteElement<dim> &fe() const { return *fe_; }
    /// The map of the reference configuration (affine on each cell).
    const dealii::Mapping<dim> &mapping() const { return *mapping_; }
    /// The element's full quadrature, the reduced one for the volumetric penalty (selective
    /// reduced integration) and the face quadrature for boundary loads.
    const dealii::Quadrature<dim>     &quadrature() const { return quadrature_; }
    const dealii::Quadrature<dim>     &reduced_quadrature() const { return reduced_quadrature_; }
    const dealii::Quadrature<dim - 1> &face_quadrature() const { return face_quadrature_; }
    /// A scalar element of the same kind and degree (for the fibre Poisson problems).
    std::unique_ptr<dealii::FiniteElement<dim>> scalar_fe() const;
    const PartDiscretisation                   &discretisation() const { return discretisation_; }

    MPI_Comm                comm() const { return comm_; }
    const dealii::IndexSet &locally_owned_dofs() const { return owned_; }
    const dealii::IndexSet &locally_relevant_dofs() const { return relevant_; }

    /// d = chi - X and U, with ghost entries (read-only views of the state).
    const dealii::TrilinosWrappers::MPI::Vector &displacement() const { return displacement_; }
    const dealii::TrilinosWrappers::MPI::Vector &velocity() const { return velocity_; }
    /// Sets d (or U) from a vector without ghosts.
    void set_displacement(const dealii::TrilinosWrappers::MPI::Vector &owned_values);
    void set_velocity(const dealii::TrilinosWrappers::MPI::Vector &owned_values);
    /// chi = X + d as an FE field, without ghosts.
    dealii::TrilinosWrappers::MPI::Vector current_positions() const;
    /// An owned-only vector of this part's layout.
    dealii::TrilinosWrappers::MPI::Vector make_vector() const;

    double       reference_volume() const;
    unsigned int n_dofs() const { return dof_handler_.n_dofs(); }

  private:
    std::string                                   name_;
    PartDiscretisation                            discretisation_;
    MPI_Comm                                      comm_;
    dealii::parallel::shared::Triangulation<dim>  triangulation_;
    std::unique_ptr<dealii::FiniteElement<dim>>   fe_;
    std::unique_ptr<dealii::Mapping<dim>>         mapping_;
    dealii::Quadrature<dim>                       quadrature_, reduced_quadrature_;
    dealii::Quadrature<dim - 1>                   face_quadrature_;
    dealii::DoFHandler<dim>                       dof_handler_;
    dealii::IndexSet                              owned_, relevant_;
    dealii::TrilinosWrappers::MPI::Vector         reference_positions_, displacement_, velocity_;
  };
} // namespace valsalva::structure
