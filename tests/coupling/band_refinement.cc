// Structure-aware refinement: the relaxing ring on a coarse box (8 x 8 cells) whose fluid mesh is
// refined to level 5 in a band around the ring and re-refined as the ring moves, against the same
// scene on the uniform level-5 mesh (32 x 32 cells), to t = 0.025 s. Expected, from the design:
//  - the coupling works at the band's spacing: h = 1 / (2^5 * 2) = 1/64 cm (Q2 nodes);
//  - the band holds fewer cells than the uniform mesh and more than the coarse one, and its cell
//    count changes as the ring moves (the band follows it);
//  - inside the band the kernels see the same mesh as on the uniform one, so the ring's shape
//    (inner radius extremes) agrees with the uniform run within 1 %, and the enclosed area
//    drifts by less than 0.5 % (exact: 0).
#include "coupled_rings.h"

using namespace valsalva::testing;

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const std::string uniform = ring_scene("prm/benchmarks/relaxing_ring_2d.prm", "output_band_uniform", "0.025");
  std::string banded = ring_scene("prm/benchmarks/relaxing_ring_2d.prm", "output_band", "0.025");
  banded = replace(banded, "0 : 1 : true\n    set Global refinements  = 5", "0 : 1 : true\n    set Global refinements  = 3");
  banded = replace(banded, "subsection Coupling\n", "subsection Coupling\n  set Band refinement level = 5\n  set Band interval = 10\n");
  out() << "uniform: ";
  if (run_scene_reporting_status(uniform, "band_uniform.prm").status != 0)
    return 0;
  out() << "band: ";
  if (run_scene_reporting_status(banded, "band.prm").status != 0)
    return 0;
  auto u = read_csv_columns("output_band_uniform/timeseries.csv");
  auto b = read_csv_columns("output_band/timeseries.csv");
  check_range("coupling spacing with the band (cm)", summary_value("output_band/summary.json", "eulerian_spacing"), 1 / 64.0 - 1e-12, 1 / 64.0 + 1e-12);
  check_range("band cells at the start", b["cells"].front(), 65, 1023);
  out() << "the band's cell count changes as the ring moves: "
        << (*std::min_element(b["cells"].begin(), b["cells"].end()) != max_of(b["cells"]) ? "yes" : "NO") << std::endl;
  check_range("min inner radius, band / uniform", b["ring_enclosing_min_radius"].back() / u["ring_enclosing_min_radius"].back(), 0.99, 1.01);
  check_range("max inner radius, band / uniform", b["ring_enclosing_max_radius"].back() / u["ring_enclosing_max_radius"].back(), 0.99, 1.01);
  check_range("relative drift of the enclosed area with the band",
              b["ring_enclosed_volume"].back() / b["ring_enclosed_volume"].front() - 1, -0.005, 0.005);
}
