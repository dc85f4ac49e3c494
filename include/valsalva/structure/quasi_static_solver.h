#pragma once
/**
 * Quasi-static equilibrium of one part: Newton's method with load stepping. Each load step
 * raises the load factor; its first Newton iteration carries the prescribed displacements to
 * their new values through the linearised system, later ones keep them. A step whose Newton iteration
 * fails (no convergence, a non-finite residual, an inverted element) is retried with half the
 * load increment, up to a given number of cut-backs. An optional line search halves a Newton
 * step that would invert an element.
 */
#include <valsalva/structure/elastic_forces.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/tensor.h>

#include <functional>
#include <map>
#include <vector>

namespace valsalva::structure
{
  struct QuasiStaticParameters
  {
    unsigned int load_steps         = 10;
    double       initial_increment  = 0; ///< fraction of the full load; 0: 1 / load_steps
    unsigned int max_iterations     = 25;
    double       relative_tolerance = 1e-10; ///< on the residual norm, relative to the largest first one
    double       absolute_tolerance = 1e-8;  ///< dyn (the residual's unit)
    unsigned int max_cutbacks       = 6;
    bool         line_search        = true;
    std::string  linear_solver      = "direct"; ///< direct (KLU) or iterative (GMRES + AMG)

    static void declare_parameters(dealii::ParameterHandler &prm);
    void        parse_parameters(dealii::ParameterHandler &prm, const std::string &path);
  };

  /// What a boundary id carries at the end of a load step.
  struct BoundaryReport
  {
    double               area = 0;          ///< reference area, cm^2
    dealii::Tensor<1, 3> force;             ///< reaction (sum of internal nodal forces), dyn
    dealii::Tensor<1, 3> mean_displacement; ///< cm
    dealii::Tensor<1, 3> mean_position;     ///< reference centroid, cm
  };

  struct LoadStepRecord
  {
    unsigned int                                   step = 0;
    double                                         load_factor = 0;
    std::vector<double>                            residual_norms; ///< one per Newton iteration, first the initial
    unsigned int                                   cutbacks = 0;
    unsigned int                                   steps_left = 0; ///< planned, if no further cut-backs
    double                                         energy   = 0;
    std::map<dealii::types::boundary_id, BoundaryReport> boundaries;
  };

  template <int dim>
  class QuasiStaticSolver
  {
  public:
    QuasiStaticSolver(Part<dim> &part, const ElasticForces<dim> &forces, const PartBoundaryConditions &conditions,
                      const QuasiStaticParameters &parameters);

    /// Solves from the part's current displacement to full load; @p after_step is called after
    /// each converged step (for output). Throws ExcSceneError if a step fails after all cut-backs.
    std::vector<LoadStepRecord> solve(const std::function<void(const LoadStepRecord &)> &after_step);

  private:
    /// The prescribed values of d at load factor @p lambda: fixed and symmetry zero,
    /// displacements scaled (inhomogeneous constraints, for setting the step's start).
    void make_constraints(const double lambda, dealii::AffineConstraints<double> &constraints) const;
    /// Newton at load factor @p lambda from the part's displacement; true if converged.
    bool newton(const double lambda, LoadStepRecord &record);
    void solve_linear(const dealii::TrilinosWrappers::SparseMatrix &K, dealii::TrilinosWrappers::MPI::Vector &x,
                      const dealii::TrilinosWrappers::MPI::Vector &b) const;
    /// Assembles at @p d (which becomes the part's displacement); NaN if an element is inverted.
    double residual_norm(const dealii::TrilinosWrappers::MPI::Vector &d, const double lambda,
                         const dealii::AffineConstraints<double> &constraints, dealii::TrilinosWrappers::MPI::Vector &r,
                         dealii::TrilinosWrappers::SparseMatrix *K) const;
    void report(const double lambda, LoadStepRecord &record) const;

    Part<dim>                          &part_;
    const ElasticForces<dim>           &forces_;
    const PartBoundaryConditions       &conditions_;
    QuasiStaticParameters               parameters_;
    dealii::AffineConstraints<double>   homogeneous_;
    /// Per constrained id: the axis of its normal (symmetry planes).
    std::map<dealii::types::boundary_id, unsigned int> symmetry_axis_;
    dealii::TrilinosWrappers::SparseMatrix tangent_;
    double                                 load_scale_ = 0; ///< largest first residual of a step so far
  };
} // namespace valsalva::structure
