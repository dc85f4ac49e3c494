#pragma once
/**
 * The forces of a part in its current configuration, for Newton's method and for the immersed
 * method: the residual r_i = int P : grad phi_i dX + tether terms - boundary loads (so that the
 * nodal force is f = -r), its derivative K = dr/dd, and the strain energy. The isochoric laws
 * use the part's full quadrature; the volumetric penalty the reduced one (selective reduced
 * integration); pressure loads are follower loads on the reference faces.
 */
#include <valsalva/structure/fibres.h>
#include <valsalva/structure/materials.h>
#include <valsalva/structure/part.h>
#include <valsalva/structure/part_boundary_conditions.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/lac/vector.h>

namespace valsalva::structure
{
  /// Cell averages for output and summaries.
  struct CellQuantities
  {
    dealii::Vector<float> jacobian, fibre_stretch, von_mises_kPa;
  };

  template <int dim>
  class ElasticForces
  {
  public:
    ElasticForces(const Part<dim> &part, const MaterialMap &materials, const FibreField<dim> &fibres,
                  const PartBoundaryConditions &conditions);

    /**
     * Assembles at the displacement @p d (with ghosts) and velocity @p U (with ghosts, for the
     * tether damping) with loads scaled by @p load_factor: the residual (constrained entries set
     * by @p constraints), optionally the tangent, and optionally the residual without
     * constraints (@p raw_residual, for reaction forces). Returns the strain energy (isochoric,
     * volumetric and tether; rank sum), or NaN if an element is inverted (J <= 0) anywhere.
     */
    double assemble(const dealii::TrilinosWrappers::MPI::Vector &d, const dealii::TrilinosWrappers::MPI::Vector &U,
                    const double load_factor, const dealii::AffineConstraints<double> &constraints,
                    dealii::TrilinosWrappers::MPI::Vector &residual, dealii::TrilinosWrappers::SparseMatrix *tangent,
                    dealii::TrilinosWrappers::MPI::Vector *raw_residual = nullptr) const;

    /// The nodal force vector f = -r at full load, without constraints (for the IB method).
    double nodal_forces(const dealii::TrilinosWrappers::MPI::Vector &d, const dealii::TrilinosWrappers::MPI::Vector &U,
                        dealii::TrilinosWrappers::MPI::Vector &f) const;

    CellQuantities cell_quantities(const dealii::TrilinosWrappers::MPI::Vector &d) const;

    /// The smallest det F at the quadrature points of the last assembly (the Gauss points and
    /// the volumetric penalty's reduced points), over all ranks: how close the part is to an
    /// inverted element (0 or less: inverted). A folding element's forces grow without bound as
    /// it approaches 0, and they drive the fluid with them.
    double smallest_jacobian() const { return smallest_jacobian_; }

    /**
     * How stiff the part is against stretch where it is stiffest, for the explicit step limit:
     * the equivalent_stretch_modulus of the isochoric laws at the displacement @p d (with
     * ghosts), averaged by volume over the quadrature points whose current positions fall in
     * one cube of side @p patch, and the largest such average (over all ranks). The unstable
     * modes live on the fluid grid's scale, so @p patch is the Eulerian node spacing: a stiff
     * spot much smaller (a sliver, a point at a commissure) cannot carry one. @p patch <= 0:
     * the largest value at any quadrature point.
     */
    double largest_stretch_modulus(const dealii::TrilinosWrappers::MPI::Vector &d, const double patch) const;

  private:
    const Material &material_of(const dealii::types::material_id id) const;

    /// The lowest active-cell index of an element found inverted by the last assembly.
    mutable unsigned int          first_inverted_cell_ = dealii::numbers::invalid_unsigned_int;
    mutable double                smallest_jacobian_   = 1; ///< of the last assembly
    const Part<dim>              &part_;
    const MaterialMap            &materials_;
    const FibreField<dim>        &fibres_;
    const PartBoundaryConditions &conditions_;
    /// The stop's offset at the quadrature points of each locally owned cell (by active index).
    std::vector<std::vector<double>> stop_offsets_;
    bool                          has_volumetric_ = false;
  };

  /**
   * The Lagrangian force density F with int F . phi_i dX = f_i: a consistent mass matrix
   * (CG solve) or a lumped one (HRZ: the diagonal scaled to the total mass, positive for every
   * element kind, exact for the total force).
   */
  template <int dim>
  class ForceDensityProjection
  {
  public:
    ForceDensityProjection(const Part<dim> &part, const bool lumped);
    void project(const dealii::TrilinosWrappers::MPI::Vector &nodal_forces,
                 dealii::TrilinosWrappers::MPI::Vector       &density) const;

  private:
    bool                                   lumped_;
    dealii::TrilinosWrappers::SparseMatrix mass_;
    dealii::TrilinosWrappers::MPI::Vector  lumped_mass_, inverse_lumped_mass_;
  };
} // namespace valsalva::structure
