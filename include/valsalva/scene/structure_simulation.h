#pragma once
/**
 * The run of a structure-only scene: builds every part (mesh, fibres) once, then, for each
 * parameter set of the sweep, solves each part's quasi-static problem with load stepping.
 * After every load step it writes the part's fields (<set>/<part>.pvd: displacement, J, fibre
 * stretch, von Mises stress, fibre frame, material id) and summary.json, so that a run that
 * stops early keeps what it has; progress lines give step, load factor, Newton iterations and ETA.
 */
#include <valsalva/io/output_files.h>
#include <valsalva/scene/scene.h>
#include <valsalva/structure/elastic_forces.h>
#include <valsalva/structure/fibres.h>
#include <valsalva/structure/part.h>
#include <valsalva/structure/quasi_static_solver.h>

#include <deal.II/base/conditional_ostream.h>

#include <memory>
#include <vector>

namespace valsalva
{
  template <int dim>
  class StructureSimulation
  {
  public:
    /// Builds the parts and their fibres (no solve).
    StructureSimulation(Scene &scene, MPI_Comm comm, std::ostream &log);

    /// Lines for a dry run: per part its element, cells and DoFs.
    std::vector<std::string> report() const;
    /// Solves every run and part; returns the path of summary.json.
    std::string run();

    /// One converged load step of one part, as summary.json lists it.
    struct StepSummary
    {
      structure::LoadStepRecord record;
      double max_displacement = 0, mean_fibre_stretch = 0, max_fibre_stretch = 0, max_von_mises_kPa = 0,
             mean_jacobian = 0;
    };
    /// The runs' names (parameter sets) and their results: [run][part][step].
    const std::vector<std::string> &run_names() const { return run_names_; }
    const std::vector<std::vector<std::vector<StepSummary>>> &results() const { return results_; }

  private:
    struct BuiltPart
    {
      const structure::PartParameters                 *parameters;
      std::unique_ptr<structure::Part<dim>>            part;
      std::unique_ptr<structure::FibreField<dim>>      fibres;
    };

    StepSummary summarise(const BuiltPart &part, const structure::CellQuantities &cells,
                          const structure::LoadStepRecord &record) const;
    void write_summary(const std::string &status, const std::string &error) const;

    Scene                                   &scene_;
    MPI_Comm                                 comm_;
    dealii::ConditionalOStream               log_;
    std::vector<BuiltPart>                   parts_;
    /// Results so far: per run, per part, per step.
    std::vector<std::string>                                  run_names_;
    std::vector<std::vector<std::vector<StepSummary>>>        results_;
    double                                                    wall_time_ = 0;
  };
} // namespace valsalva
