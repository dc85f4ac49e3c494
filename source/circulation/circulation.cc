#include <valsalva/base/exceptions.h>
#include <valsalva/base/parameters.h>
#include <valsalva/base/units.h>
#include <valsalva/circulation/circulation.h>

#include <algorithm>
#include <cmath>

namespace valsalva::circulation
{
  using namespace dealii;

  namespace
  {
    std::string subsection_name(const types::boundary_id id)
    {
      return "Boundary " + std::to_string(id);
    }
  } // namespace

  std::unique_ptr<BoundaryModel> BoundaryModelParameters::make_model() const
  {
    if (model == "source")
      return std::make_unique<PressureSource>(waveform.make_waveform(), pressure_unit, source_resistance, ramp_time);
    return std::make_unique<WindkesselOutlet>(ThreeElementWindkessel(characteristic_resistance, peripheral_resistance,
                                                                     compliance, initial_pressure, distal_pressure),
                                              ramp_time);
  }

  void CirculationParameters::declare_parameters(ParameterHandler &prm, const std::vector<types::boundary_id> &ids)
  {
    prm.enter_subsection("Circulation");
    prm.declare_entry("Coupling", "implicit", Patterns::Selection("explicit|implicit"),
                      "explicit: the paper's lagged scheme, pressures from the last step's fluxes; "
                      "implicit: the resistive part of each model acts on the new flux inside the "
                      "fluid solve (stable for stiff loads).");
    prm.declare_entry("Cycle duration", "0.8", Patterns::Double(0), "s; cycles for summary.json start at t = 0.");
    prm.declare_entry("Boundary ids", "", Patterns::Anything(),
                      "Fluid boundary ids with a model, each with Fluid boundary Type = circulation "
                      "and a subsection 'Boundary <id>' here.");
    for (const auto id : ids)
      {
        prm.enter_subsection(subsection_name(id));
        prm.declare_entry("Model", "windkessel", Patterns::Selection("source|windkessel"),
                          "source: P_in = P_source(t) - R_src Q_in (an inlet); windkessel: "
                          "C dP_wk/dt = Q_out - (P_wk - P_distal)/R_p, P_out = P_wk + R_c Q_out (an outlet).");
        WaveformParameters::declare_parameters(prm, "data/circulation/lv_pressure_idealized.csv");
        prm.declare_entry("Waveform unit", "mmHg", Patterns::Selection("mmHg|kPa|dyn/cm^2"), "Unit of the source waveform.");
        prm.declare_entry("Source resistance", "0.05", Patterns::Double(0), "R_src in mmHg s/ml (source).");
        prm.declare_entry("Characteristic resistance", "0.033", Patterns::Double(0), "R_c in mmHg s/ml (windkessel).");
        prm.declare_entry("Peripheral resistance", "0.79", Patterns::Double(0), "R_p in mmHg s/ml (windkessel).");
        prm.declare_entry("Compliance", "1.75", Patterns::Double(0), "C in ml/mmHg (windkessel).");
        prm.declare_entry("Initial pressure", "80", Patterns::Double(), "P_wk at the start time, mmHg (windkessel).");
        prm.declare_entry("Distal pressure", "0", Patterns::Double(), "P_distal (venous), mmHg (windkessel).");
        prm.declare_entry("Ramp time", "0", Patterns::Double(0),
                          "s: the imposed pressure rises smoothly from 0 over this time (0: no ramp).");
        prm.leave_subsection();
      }
    prm.leave_subsection();
  }

  std::vector<types::boundary_id> CirculationParameters::read_ids(ParameterHandler &prm)
  {
    prm.enter_subsection("Circulation");
    const auto ids = parse_boundary_ids("Circulation/Boundary ids", prm.get("Boundary ids"));
    prm.leave_subsection();
    return ids;
  }

  void CirculationParameters::parse_parameters(ParameterHandler &prm)
  {
    const auto ids = read_ids(prm);
    prm.enter_subsection("Circulation");
    implicit_coupling = prm.get("Coupling") == "implicit";
    cycle_duration    = prm.get_double("Cycle duration");
    check_positive("Circulation/Cycle duration", cycle_duration);
    models.clear();
    for (const auto id : ids)
      {
        const std::string path = "Circulation/" + subsection_name(id);
        prm.enter_subsection(subsection_name(id));
        BoundaryModelParameters &m = models[id];
        m.model                    = prm.get("Model");
        if (m.model == "source")
          m.waveform.parse_parameters(prm, path);
        const std::string unit = prm.get("Waveform unit");
        m.pressure_unit = unit == "mmHg" ? units::mmHg : unit == "kPa" ? units::kPa : 1.0;
        m.source_resistance         = units::resistance_to_cgs(prm.get_double("Source resistance"));
        m.characteristic_resistance = units::resistance_to_cgs(prm.get_double("Characteristic resistance"));
        const bool windkessel       = m.model == "windkessel";
        m.peripheral_resistance     = units::resistance_to_cgs(windkessel ? get_positive(prm, "Peripheral resistance", path) :
                                                                            prm.get_double("Peripheral resistance"));
        m.compliance                = units::compliance_to_cgs(windkessel ? get_positive(prm, "Compliance", path) :
                                                                            prm.get_double("Compliance"));
        m.initial_pressure          = units::mmHg_to_cgs(prm.get_double("Initial pressure"));
        m.distal_pressure           = units::mmHg_to_cgs(prm.get_double("Distal pressure"));
        m.ramp_time                 = prm.get_double("Ramp time");
        prm.leave_subsection();
      }
    prm.leave_subsection();
  }

  void CycleStatistics::add(const double t, const double flow, const double pressure)
  {
    if (started_)
      {
        const double     dt    = t - last_t_;
        const double     mid   = 0.5 * (t + last_t_);
        const std::size_t index = static_cast<std::size_t>(std::max(0.0, std::floor(mid / cycle_duration_ + 1e-9)));
        if (cycles_.size() <= index)
          cycles_.resize(index + 1);
        Cycle &c = cycles_[index];
        // Trapezoidal volumes of the forward and backward parts of the flow.
        const double q = 0.5 * (flow + last_flow_);
        c.forward += std::max(q, 0.0) * dt;
        c.backward += std::max(-q, 0.0) * dt;
        c.peak_flow    = std::max(c.peak_flow, flow);
        c.max_pressure = std::max(c.max_pressure, pressure);
        c.min_pressure = std::min(c.min_pressure, pressure);
        c.end          = t;
      }
    started_   = true;
    last_t_    = t;
    last_flow_ = flow;
  }

  std::vector<io::JsonObject> CycleStatistics::cycles(const bool include_partial, const bool outlet) const
  {
    std::vector<io::JsonObject> result;
    for (std::size_t k = 0; k < cycles_.size(); ++k)
      {
        const Cycle &c        = cycles_[k];
        const bool   complete = c.end >= (k + 1) * cycle_duration_ - 1e-9 * cycle_duration_;
        if (!complete && !include_partial)
          continue;
        io::JsonObject o;
        o.set("cycle", static_cast<long long>(k))
          .set("complete", std::string(complete ? "yes" : "no"))
          .set(outlet ? "stroke_volume_ml" : "forward_volume_ml", c.forward)
          .set(outlet ? "regurgitant_volume_ml" : "backward_volume_ml", c.backward)
          .set("net_volume_ml", c.forward - c.backward)
          .set("cardiac_output_l_per_min", (c.forward - c.backward) / cycle_duration_ * 60 / 1000)
          .set("peak_flow_ml_per_s", c.peak_flow)
          .set(outlet ? "systolic_pressure_mmHg" : "max_pressure_mmHg", c.max_pressure)
          .set(outlet ? "diastolic_pressure_mmHg" : "min_pressure_mmHg", c.min_pressure);
        result.push_back(o);
      }
    return result;
  }

  Circulation::Circulation(const CirculationParameters &parameters)
    : parameters_(parameters)
  {
    for (const auto &[id, p] : parameters_.models)
      {
        models_[id] = p.make_model();
        statistics_.emplace(id, CycleStatistics(parameters_.cycle_duration));
      }
  }

  std::vector<types::boundary_id> Circulation::boundary_ids() const
  {
    std::vector<types::boundary_id> ids;
    for (const auto &[id, m] : models_)
      ids.push_back(id);
    return ids;
  }

  void Circulation::start(const double t0)
  {
    for (auto &[id, model] : models_)
      {
        model->start(t0);
        const auto values = model->quantity_values();
        statistics_.at(id).add(t0, values[model->flow_index()], values[model->pressure_index()]);
      }
  }

  PressureLaw Circulation::pressure_law(const types::boundary_id id, const double t_new, const double dt) const
  {
    return models_.at(id)->pressure_law(t_new, dt, parameters_.implicit_coupling);
  }

  void Circulation::accept(const double t_new, const double dt, const std::map<types::boundary_id, double> &fluxes)
  {
    for (auto &[id, model] : models_)
      {
        model->accept(t_new, dt, fluxes.at(id));
        const auto values = model->quantity_values();
        statistics_.at(id).add(t_new, values[model->flow_index()], values[model->pressure_index()]);
      }
  }

  std::vector<std::string> Circulation::column_names() const
  {
    std::map<std::string, unsigned int> count;
    for (const auto &[id, model] : models_)
      ++count[parameters_.models.at(id).model];
    std::vector<std::string> names;
    for (const auto &[id, model] : models_)
      for (const auto &name : model->quantity_names())
        names.push_back(count[parameters_.models.at(id).model] > 1 ? name + "_" + std::to_string(id) : name);
    return names;
  }

  std::vector<double> Circulation::column_values() const
  {
    std::vector<double> values;
    for (const auto &[id, model] : models_)
      for (const double v : model->quantity_values())
        values.push_back(v);
    return values;
  }

  std::vector<double> CycleStatistics::state() const
  {
    std::vector<double> s = {double(started_), last_t_, last_flow_, double(cycles_.size())};
    for (const auto &c : cycles_)
      s.insert(s.end(), {c.forward, c.backward, c.peak_flow, c.max_pressure, c.min_pressure, c.end});
    return s;
  }

  void CycleStatistics::set_state(const std::vector<double> &s)
  {
    AssertThrow(s.size() >= 4 && s.size() == 4 + 6 * static_cast<std::size_t>(s[3]),
                ExcMessage("The checkpoint's cycle statistics have " + std::to_string(s.size()) + " numbers, which "
                           "does not match their cycle count."));
    started_   = s[0] != 0;
    last_t_    = s[1];
    last_flow_ = s[2];
    cycles_.resize(static_cast<std::size_t>(s[3]));
    for (std::size_t i = 0; i < cycles_.size(); ++i)
      {
        const double *c = &s[4 + 6 * i];
        cycles_[i]      = {c[0], c[1], c[2], c[3], c[4], c[5]};
      }
  }

  void Circulation::save(io::StateArchive &archive) const
  {
    for (const auto &[id, model] : models_)
      {
        archive.set("circulation/boundary " + std::to_string(id) + "/model", model->state());
        archive.set("circulation/boundary " + std::to_string(id) + "/cycles", statistics_.at(id).state());
      }
  }

  void Circulation::load(const io::StateArchive &archive)
  {
    for (auto &[id, model] : models_)
      {
        model->set_state(archive.get("circulation/boundary " + std::to_string(id) + "/model"));
        statistics_.at(id).set_state(archive.get("circulation/boundary " + std::to_string(id) + "/cycles"));
      }
  }

  io::JsonObject Circulation::summary() const
  {
    // Flows are the model's own sign: Q_in into the fluid for a source, Q_out out of it for a
    // Windkessel, so that the forward volume of an outlet is its stroke volume.
    io::JsonObject result;
    result.set("coupling", std::string(parameters_.implicit_coupling ? "implicit" : "explicit"))
      .set("cycle_duration_s", parameters_.cycle_duration);
    for (const auto &[id, model] : models_)
      {
        io::JsonObject boundary;
        const auto     cycles = statistics_.at(id).cycles(true, parameters_.models.at(id).model == "windkessel");
        boundary.set("model", parameters_.models.at(id).model).set("cycles", cycles);
        result.set("boundary_" + std::to_string(id), boundary);
      }
    return result;
  }
} // namespace valsalva::circulation
