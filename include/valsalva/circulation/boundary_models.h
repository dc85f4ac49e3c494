#pragma once
/**
 * Reduced-order models that set the pressure on one open boundary of the fluid from the flux
 * through it. Q is always the fluid's outward flux there (cm^3/s; in 2D per cm of depth).
 *
 * A step to t_new goes: pressure_law(t_new, dt, implicit) gives P = offset + resistance Q_new,
 * which the fluid imposes as the normal traction -P n; after the fluid step, accept() gets the
 * new flux and advances the model's state.
 *   - explicit coupling (the paper's lagged, Godunov-split scheme): resistance = 0 and the flux
 *     part of the pressure uses the last flux;
 *   - implicit coupling: the resistive part acts on the new flux inside the fluid solve, which
 *     stays stable for stiff loads (large resistances, small time steps).
 */
#include <valsalva/circulation/waveform.h>
#include <valsalva/circulation/windkessel.h>

#include <memory>
#include <string>
#include <vector>

namespace valsalva::circulation
{
  class BoundaryModel
  {
  public:
    explicit BoundaryModel(const double ramp_time)
      : ramp_time_(ramp_time)
    {}
    virtual ~BoundaryModel() = default;

    /// The state at the start time @p t0, with the fluid at rest.
    virtual void start(const double t0) { (void)t0; }
    /// The pressure (dyn/cm^2) to impose during the step to @p t_new.
    virtual PressureLaw pressure_law(const double t_new, const double dt, const bool implicit) const = 0;
    /// Ends the step: the outward flux at @p t_new under the law last returned.
    virtual void accept(const double t_new, const double dt, const double flux) = 0;

    /// Output quantities after the last accepted step, in clinical units (mmHg, ml/s).
    virtual std::vector<std::string> quantity_names() const = 0;
    virtual std::vector<double>      quantity_values() const = 0;
    /// Which of the quantities are the boundary's pressure and flow for cycle statistics.
    virtual unsigned int pressure_index() const = 0;
    virtual unsigned int flow_index() const     = 0;

    /// The model's state after the last accepted step, as numbers (checkpoints), and back.
    virtual std::vector<double> state() const                           = 0;
    virtual void                set_state(const std::vector<double> &s) = 0;

  protected:
    /// 0 -> 1 over the ramp time (smooth, 1/2 (1 - cos)): scales the imposed pressure so that
    /// a run can start from rest without a pressure shock.
    double ramp(const double t) const;

  private:
    double ramp_time_;
  };

  /// Inlet: P_in = P_source(t) - R_src Q_in, Q_in = -Q the flow into the fluid.
  class PressureSource : public BoundaryModel
  {
  public:
    /// @p waveform gives pressures in units of @p unit dyn/cm^2 (units::mmHg for mmHg);
    /// @p resistance in dyn s/cm^5.
    PressureSource(std::unique_ptr<Waveform> waveform, const double unit, const double resistance,
                   const double ramp_time);
    void                     start(const double t0) override;
    PressureLaw              pressure_law(const double t_new, const double dt, const bool implicit) const override;
    void                     accept(const double t_new, const double dt, const double flux) override;
    std::vector<std::string> quantity_names() const override { return {"P_LV", "P_in", "Q_in"}; }
    std::vector<double>      quantity_values() const override;
    unsigned int             pressure_index() const override { return 1; }
    unsigned int             flow_index() const override { return 2; }
    std::vector<double>      state() const override { return {flux_, source_pressure_, imposed_pressure_}; }
    void                     set_state(const std::vector<double> &s) override;

  private:
    std::unique_ptr<Waveform> waveform_;
    double                    unit_, resistance_;
    double                    flux_ = 0, source_pressure_ = 0, imposed_pressure_ = 0; // CGS
    mutable PressureLaw       last_law_;
  };

  /// Outlet: the three-element Windkessel, P_out = P_wk + R_c Q_out.
  class WindkesselOutlet : public BoundaryModel
  {
  public:
    WindkesselOutlet(const ThreeElementWindkessel &windkessel, const double ramp_time);
    PressureLaw              pressure_law(const double t_new, const double dt, const bool implicit) const override;
    void                     accept(const double t_new, const double dt, const double flux) override;
    std::vector<std::string> quantity_names() const override { return {"P_out", "P_wk", "Q_out"}; }
    std::vector<double>      quantity_values() const override;
    unsigned int             pressure_index() const override { return 0; }
    unsigned int             flow_index() const override { return 2; }
    std::vector<double>      state() const override { return {flux_, imposed_pressure_, windkessel_.pressure()}; }
    void                     set_state(const std::vector<double> &s) override;

  private:
    ThreeElementWindkessel windkessel_;
    double                 flux_ = 0, imposed_pressure_ = 0;
    mutable PressureLaw    last_law_;
  };
} // namespace valsalva::circulation
