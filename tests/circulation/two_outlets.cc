// Any number of circulation models: a 2D channel fed by the LV source at its left end (id 0)
// and drained by two Windkessels, one at the right end (id 1) and one on the top wall (id 3).
// The source is a gentle pulse, 20 sin^2(pi t / 0.2) mmHg, into Windkessels starting at 0: with
// the LV waveform this short channel carries 600 ml/s (Re above 100) and its traction
// boundaries go unstable, which is not what this test is about.
// Properties that must hold: the time series names each Windkessel's columns with its id
// (P_out_1, Q_out_3, ...) and the source's without a suffix; mass is conserved,
// Q_in = Q_out_1 + Q_out_3 to solver tolerance; the two outlets, with equal Windkessels but
// different paths from the inlet, do not carry the same flow (so the models are not mixed up);
// summary.json has a block per boundary.
#include "../tests.h"

using namespace valsalva::testing;

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const std::string scene = R"(
subsection Scene
  set Effects          = fluid, circulation
  set Output directory = two_outlets_output
end
subsection Time stepping
  set Time step = 0.002
  set End time  = 0.2
end
subsection Fluid
  set Viscosity              = 5
  set Grad-div stabilization = 5
  subsection Mesh
    set Generator           = subdivided_hyper_rectangle
    set Generator arguments = 6, 2 : 0, 0 : 3, 1 : true
    set Global refinements  = 1
  end
  subsection Boundary conditions
    set Boundary ids = 0, 1, 2, 3
    subsection Boundary 0
      set Type                = circulation
      set Tangential velocity = zero
    end
    subsection Boundary 1
      set Type                = circulation
      set Tangential velocity = zero
    end
    subsection Boundary 2
      set Type = no-slip
    end
    subsection Boundary 3
      set Type                   = circulation
      set Tangential velocity    = zero
      set Backflow stabilization = 1
    end
  end
end
subsection Circulation
  set Boundary ids = 0, 1, 3
  subsection Boundary 0
    set Model               = source
    set Waveform type       = expression
    set Waveform expression = 20*sin(pi*t/0.2)^2
  end
  subsection Boundary 1
    set Model            = windkessel
    set Initial pressure = 0
  end
  subsection Boundary 3
    set Model            = windkessel
    set Initial pressure = 0
  end
end
subsection Output
  set Field output interval = 0
end
)";
  run_scene_reporting_status(scene, "two_outlets.prm");
  auto csv = read_csv_columns("two_outlets_output/timeseries.csv");
  for (const std::string column : {"P_LV", "P_in", "Q_in", "P_out_1", "P_wk_1", "Q_out_1", "P_out_3", "P_wk_3", "Q_out_3"})
    out() << "column " << column << ": " << (csv.count(column) ? "yes" : "NO") << std::endl;
  double imbalance = 0, scale = 0, difference = 0;
  for (unsigned int k = 0; k < csv["time"].size(); ++k)
    {
      imbalance  = std::max(imbalance, std::abs(csv["Q_in"][k] - csv["Q_out_1"][k] - csv["Q_out_3"][k]));
      scale      = std::max(scale, std::abs(csv["Q_in"][k]));
      difference = std::max(difference, std::abs(csv["Q_out_1"][k] - csv["Q_out_3"][k]));
    }
  check_range("max |Q_in - Q_out_1 - Q_out_3| / max |Q_in|", imbalance / scale, 0, 1e-4);
  check_range("max |Q_out_1 - Q_out_3| / max |Q_in|", difference / scale, 1e-3, 10);
  const std::string summary = read_file("two_outlets_output/summary.json");
  for (const std::string key : {"\"boundary_0\"", "\"boundary_1\"", "\"boundary_3\"", "\"stroke_volume_ml\""})
    out() << "summary has " << key << ": " << (summary.find(key) != std::string::npos ? "yes" : "NO") << std::endl;
}
