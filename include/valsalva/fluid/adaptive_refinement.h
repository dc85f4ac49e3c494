#pragma once
/**
 * Adaptive refinement of the Eulerian mesh: by an error indicator (Kelly estimator of the
 * velocity, or the vorticity magnitude times the cell size) and/or in given boxes, within a
 * minimum and maximum refinement level. mark_cells() only sets flags; the solver refines and
 * transfers its solution (NavierStokes::execute_refinement).
 */
#include <valsalva/fluid/navier_stokes.h>

#include <deal.II/base/bounding_box.h>

namespace valsalva::fluid
{
  template <int dim>
  struct RefinementParameters
  {
    bool         enabled          = false;
    unsigned int interval         = 10; ///< steps between refinements
    std::string  indicator        = "kelly"; ///< kelly | vorticity | none
    double       refine_fraction  = 0.3;
    double       coarsen_fraction = 0.1;
    unsigned int min_level        = 0;
    unsigned int max_level        = 2;
    std::vector<dealii::BoundingBox<dim>> regions; ///< refined to max_level

    static void declare_parameters(dealii::ParameterHandler &prm);
    void        parse_parameters(dealii::ParameterHandler &prm);
  };

  /// Sets refine/coarsen flags on the active cells of the solver's mesh. Returns true if any
  /// cell (on any rank) is flagged.
  template <int dim>
  bool mark_cells(const NavierStokes<dim> &solver, const RefinementParameters<dim> &parameters,
                  dealii::parallel::distributed::Triangulation<dim> &triangulation);
} // namespace valsalva::fluid
