// The model build (valsalva::image::build_model, what valsalva-model runs) on the synthetic
// aortic root, whose geometry is known exactly (image::AorticRootPhantom, 1 mm voxels, noise).
// Expected values and where they come from:
//  - diameters within 5 % of the phantom's analytic ones (issue "From image to model",
//    must-show 1): the annulus's area-derived diameter 2.7 cm (a circle); the sinuses' maximal
//    diameter, max over z of r(z, 0) + r(z, pi) of the phantom's radius function (a lobe and the
//    opposite commissure); the sinotubular junction's maximal diameter 3.4 cm (a circle);
//  - the wall (read back from wall.msh, as the simulator reads it): no inverted cell (a
//    positive scaled Jacobian everywhere), the boundary ids 1-4, and its inner surface on the
//    phantom's exact lumen surface to within a voxel (mean within a third of one) below the bend;
//  - the leaflets close the orifice: projected open area below 1 % (must-show 3), and none
//    of their tetrahedra or of the hexahedra they are split from is inverted. The measure
//    itself is checked on a valve whose leaflets' sectors are 50 instead of 59.7 degrees wide
//    on each side (and nearly zero thickness): three wedges of 2 x 10 degrees stay open, 1/6 of
//    a circular orifice (the phantom's narrowest section below the commissures is the circular
//    annulus), to within 7 % (rasterisation and the plates' remaining thickness);
//  - the produced meshes load as the simulator's parts (must-show 4) and give the forces that
//    hold for any correct assembly: zero elastic forces in the stress-free reference state and
//    after a rigid translation a (Driessen fresh leaflet with its Poisson fibres, P2); on the
//    tethered wall (Q1, neo-Hookean) a rigid translation gives the total tether force
//    -kappa |V| a exactly;
//  - bad model files stop with messages that name the entry (spelling, range, missing file).
#include "../part_helpers.h"
#include "../tests.h"

#include <valsalva/base/units.h>
#include <valsalva/image/model_builder.h>
#include <valsalva/image/phantom.h>
#include <valsalva/structure/elastic_forces.h>

#include <deal.II/grid/grid_in.h>

#include <cmath>
#include <fstream>

using namespace valsalva;
using namespace valsalva::testing;
using namespace valsalva::image;
using namespace dealii;

namespace
{
  ModelParameters phantom_model(const std::string &folder)
  {
    ModelParameters p;
    p.image_source  = "phantom";
    p.output_folder = folder;
    p.pictures      = false;
    p.root_frame    = false; // the meshes in the phantom's own coordinates
    return p;
  }

  double force_norm(structure::Part<3> &part, const structure::ElasticForces<3> &forces,
                    const TrilinosWrappers::MPI::Vector &d, TrilinosWrappers::MPI::Vector &f)
  {
    part.set_displacement(d);
    forces.nodal_forces(part.displacement(), part.velocity(), f);
    return f.l2_norm();
  }
} // namespace

int main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const AorticRootPhantom phantom;
  std::ostringstream      log;
  const ModelReport       r = build_model(phantom_model("model"), log);
  std::cerr << log.str();

  double sinus = 0;
  for (double z = phantom.annulus_z; z <= phantom.stj_z; z += 0.01)
    sinus = std::max(sinus, phantom.radius(z, 0) + phantom.radius(z, numbers::PI));
  check_range("annulus diameter / 2.7", r.root.annulus_diameter / phantom.annulus_diameter, 0.95, 1.05);
  check_range("sinus maximal diameter / exact", r.root.sinus_diameter / sinus, 0.95, 1.05);
  check_range("STJ maximal diameter / 3.4", r.root.stj_diameter / phantom.stj_diameter, 0.95, 1.05);
  std::cerr << "diameters " << r.root.annulus_diameter << " " << r.root.sinus_diameter << " (" << sinus << ") "
            << r.root.stj_diameter << std::endl;

  // The wall as the simulator reads it.
  Triangulation<3> wall;
  {
    GridIn<3>     in(wall);
    std::ifstream file("model/wall.msh");
    in.read_msh(file);
  }
  out() << "wall.msh: " << (wall.n_active_cells() == r.wall_cells ? "all" : "NOT all") << " cells read back, boundary ids";
  for (const auto id : wall.get_boundary_ids())
    out() << " " << id;
  out() << std::endl;
  const MeshQuality quality = hexahedral_quality(wall);
  out() << "wall: inverted cells " << quality.inverted_cells << ", minimum scaled Jacobian positive: "
        << yes_no(quality.min_scaled_jacobian > 0) << std::endl;
  check_range("wall's inner surface to the exact lumen surface, mean (cm)", r.wall_to_exact_mean, 0, phantom.spacing / 3);
  check_range("wall's inner surface to the exact lumen surface, max (cm)", r.wall_to_exact_max, 0, phantom.spacing);
  std::cerr << "wall to exact surface: mean " << r.wall_to_exact_mean << ", max " << r.wall_to_exact_max << std::endl;

  check_range("closed valve: projected open area fraction", r.closure.open_area_fraction, 0, 0.01);
  out() << "leaflets: inverted tetrahedra " << r.leaflet_quality.inverted_cells << ", inverted hexahedra before the split "
        << r.leaflet_hex_quality.inverted_cells << std::endl;
  std::cerr << "leaflet quality: tetrahedra min " << r.leaflet_quality.min_volume_quality << " median "
            << r.leaflet_quality.median_volume_quality << " slivers " << r.leaflet_quality.slivers << std::endl;
  {
    ModelParameters narrow             = phantom_model("narrow");
    narrow.leaflets.half_angle_degrees = 50;
    narrow.leaflets.thickness          = 0.01; // a thick plate's slanted faces would cover part of the wedges
    narrow.leaflets.cells_through      = 1;
    const ModelReport gaps             = build_model(narrow, log);
    check_range("leaflets of 50-degree half sectors: open area / (1/6)", gaps.closure.open_area_fraction * 6, 0.93, 1.03);
    std::cerr << "open area with 50-degree sectors " << gaps.closure.open_area_fraction << std::endl;
  }

  // The leaflet as the simulator reads it: P2 on the tetrahedra of leaflet-1.msh.
  {
    structure::PartDiscretisation d;
    d.element        = "P2";
    d.mesh.source    = "file";
    d.mesh.file_name = "model/leaflet-1.msh";
    structure::Part<3> leaflet("leaflet", d, MPI_COMM_WORLD);
    out() << "leaflet-1.msh: P2 tetrahedra, boundary ids";
    for (const auto id : leaflet.triangulation().get_boundary_ids())
      out() << " " << id;
    out() << std::endl;
    const structure::FibreField<3> fibres(leaflet, structure::FibreParameters::idealised_leaflet());
    structure::MaterialMap         materials;
    structure::Material            m;
    m.isochoric = std::make_unique<structure::DriessenLeaflet>(structure::DriessenParameters::named("fresh"),
                                                               structure::MatrixSubtraction::stress_free);
    materials.emplace(0, std::move(m));
    const structure::PartBoundaryConditions none;
    const structure::ElasticForces<3>       forces(leaflet, materials, fibres, none);
    auto                                    f = leaflet.make_vector();
    // The scale: forces of a 10 % uniaxial stretch along x (isochoric laws see no dilation).
    auto stretch = rigid_translation<3>(leaflet, Tensor<1, 3>());
    {
      const auto x = leaflet.current_positions();
      for (const auto i : leaflet.locally_owned_dofs())
        stretch[i] = 0;
      std::vector<types::global_dof_index> dofs(leaflet.fe().n_dofs_per_cell());
      for (const auto &cell : leaflet.dof_handler().active_cell_iterators())
        if (cell->is_locally_owned())
          {
            cell->get_dof_indices(dofs);
            for (unsigned int i = 0; i < dofs.size(); ++i)
              if (leaflet.fe().system_to_component_index(i).first == 0 && leaflet.locally_owned_dofs().is_element(dofs[i]))
                stretch[dofs[i]] = 0.1 * x[dofs[i]];
          }
      stretch.compress(VectorOperation::insert);
    }
    const double scale = force_norm(leaflet, forces, stretch, f);
    check_range("leaflet: |f| at rest / |f| at a 10 % uniaxial stretch", force_norm(leaflet, forces, leaflet.make_vector(), f) / scale, 0, 1e-10);
    check_range("leaflet: |f| after a rigid translation / |f| at a 10 % uniaxial stretch",
                force_norm(leaflet, forces, rigid_translation<3>(leaflet, Tensor<1, 3>({0.1, -0.2, 0.05})), f) / scale, 0, 1e-9);
  }
  {
    structure::PartDiscretisation d;
    d.element        = "Q1";
    d.mesh.source    = "file";
    d.mesh.file_name = "model/wall.msh";
    structure::Part<3>         part("wall", d, MPI_COMM_WORLD);
    const structure::FibreField<3> fibres(part, structure::FibreParameters());
    structure::MaterialMap     materials;
    structure::Material        m;
    m.isochoric = std::make_unique<structure::IsochoricNeoHookean>(100 * units::kPa);
    materials.emplace(0, std::move(m));
    structure::PartBoundaryConditions tethers;
    tethers.tether_stiffness = 1e6;
    const structure::ElasticForces<3> forces(part, materials, fibres, tethers);
    auto               f = part.make_vector();
    const Tensor<1, 3> a({0.01, 0.02, -0.03});
    force_norm(part, forces, rigid_translation<3>(part, a), f);
    const Tensor<1, 3> expected = -tethers.tether_stiffness * part.reference_volume() * a;
    check_range("tethered wall: total force after a rigid translation, |F - (-kappa V a)| / |kappa V a|",
                (total_force<3>(part, f) - expected).norm() / expected.norm(), 0, 1e-9);
  }

  // Bad input names the entry.
  std::ofstream("typo.prm") << "subsection Wall\n  set Thicknes = 0.1\nend\n";
  out() << "misspelled entry named: "
        << yes_no(fails_naming([] { ModelParameters::read("typo.prm"); }, {"Thicknes", "Wall", "Thickness"})) << std::endl;
  std::ofstream("missing.prm") << "subsection Image\n  set File = no_such_ct.nii.gz\nend\n";
  out() << "missing image named: " << yes_no(fails_naming([] { ModelParameters::read("missing.prm"); }, {"Image/File", "no_such_ct.nii.gz"}))
        << std::endl;
  std::ofstream("range.prm") << "subsection Image\n  set Source = phantom\nend\nsubsection Wall\n  set Thickness = -0.1\nend\n";
  out() << "negative thickness named: " << yes_no(fails_naming([] { ModelParameters::read("range.prm"); }, {"Thickness", "-0.1"}))
        << std::endl;
  std::ofstream("window.prm") << "subsection Image\n  set Source = phantom\nend\nsubsection Segmentation\n  set Intensity window = 800, 200\nend\n";
  out() << "inverted window named: "
        << yes_no(fails_naming([] { ModelParameters::read("window.prm"); }, {"Segmentation/Intensity window", "800, 200"}))
        << std::endl;
}
