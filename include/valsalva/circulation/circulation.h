#pragma once
/**
 * The circulation effect: one reduced-order model per open boundary of the fluid (an LV
 * pressure source through a resistance at an inlet, a Windkessel at an outlet; any number of
 * each), their coupling to the fluid, their output columns and per-cycle hemodynamics.
 *
 *   subsection Circulation
 *     set Coupling       = implicit        # explicit | implicit
 *     set Cycle duration = 0.8             # s, for the per-cycle statistics
 *     set Boundary ids   = 0, 1
 *     subsection Boundary 0
 *       set Model = source                 # P_in = P_LV(t) - R_src Q_in
 *       ...
 *     end
 *     subsection Boundary 1
 *       set Model = windkessel             # three-element Windkessel
 *       ...
 *     end
 *   end
 *
 * Clinical units in the scene (mmHg, ml, ml/s, mmHg s/ml, ml/mmHg); CGS inside (base/units.h).
 * This class knows nothing of the fluid: it turns fluxes into pressure laws.
 */
#include <valsalva/circulation/boundary_models.h>
#include <valsalva/circulation/waveform.h>
#include <valsalva/io/output_files.h>
#include <valsalva/io/state_archive.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/types.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace valsalva::circulation
{
  struct BoundaryModelParameters
  {
    std::string        model = "windkessel"; ///< source | windkessel
    WaveformParameters waveform;
    double             pressure_unit = 0; ///< dyn/cm^2 per waveform unit
    double             source_resistance = 0;           ///< dyn s/cm^5
    double             characteristic_resistance = 0;   ///< dyn s/cm^5
    double             peripheral_resistance = 0;       ///< dyn s/cm^5
    double             compliance = 0;                  ///< cm^5/dyn
    double             initial_pressure = 0;            ///< dyn/cm^2
    double             distal_pressure = 0;             ///< dyn/cm^2
    double             ramp_time = 0;                   ///< s

    std::unique_ptr<BoundaryModel> make_model() const;
  };

  struct CirculationParameters
  {
    bool   implicit_coupling = true;
    double cycle_duration    = 0.8;
    std::map<dealii::types::boundary_id, BoundaryModelParameters> models;

    static void declare_parameters(dealii::ParameterHandler &prm, const std::vector<dealii::types::boundary_id> &ids);
    /// The ids listed in Circulation/Boundary ids (for the first pass over a scene).
    static std::vector<dealii::types::boundary_id> read_ids(dealii::ParameterHandler &prm);
    void parse_parameters(dealii::ParameterHandler &prm);
  };

  /// Per-cycle volumes, peak flow and pressure range of one boundary's flow and pressure.
  class CycleStatistics
  {
  public:
    explicit CycleStatistics(const double cycle_duration)
      : cycle_duration_(cycle_duration)
    {}
    /// A step from the last sample to (@p t, @p flow ml/s, @p pressure mmHg).
    void add(const double t, const double flow, const double pressure);
    /// Completed cycles (and the current one if @p include_partial), as JSON objects; an
    /// @p outlet names its forward volume the stroke volume, its pressure range systolic and
    /// diastolic.
    std::vector<io::JsonObject> cycles(const bool include_partial, const bool outlet) const;
    /// Everything above as numbers (checkpoints), and back.
    std::vector<double> state() const;
    void                set_state(const std::vector<double> &s);

  private:
    struct Cycle
    {
      double forward = 0, backward = 0, peak_flow = 0, max_pressure = -1e300, min_pressure = 1e300, end = 0;
    };
    double             cycle_duration_;
    bool               started_ = false;
    double             last_t_ = 0, last_flow_ = 0;
    std::vector<Cycle> cycles_;
  };

  class Circulation
  {
  public:
    explicit Circulation(const CirculationParameters &parameters);

    std::vector<dealii::types::boundary_id> boundary_ids() const;
    bool implicit_coupling() const { return parameters_.implicit_coupling; }

    /// Records the initial state (fluid at rest: zero fluxes) at the start time.
    void start(const double t0);
    /// The pressure law of boundary @p id for the step to @p t_new.
    PressureLaw pressure_law(const dealii::types::boundary_id id, const double t_new, const double dt) const;
    /// Ends the step: the outward flux of every model's boundary.
    void accept(const double t_new, const double dt, const std::map<dealii::types::boundary_id, double> &fluxes);

    /// Column names and values for timeseries.csv (with a _<id> suffix when a kind of model
    /// appears more than once).
    std::vector<std::string> column_names() const;
    std::vector<double>      column_values() const;
    /// Per-cycle hemodynamics of every boundary, for summary.json.
    io::JsonObject summary() const;

    /// The models' states and cycle statistics, for a checkpoint (and back).
    void save(io::StateArchive &archive) const;
    void load(const io::StateArchive &archive);

  private:
    CirculationParameters                                            parameters_;
    std::map<dealii::types::boundary_id, std::unique_ptr<BoundaryModel>> models_;
    std::map<dealii::types::boundary_id, CycleStatistics>            statistics_;
  };
} // namespace valsalva::circulation
