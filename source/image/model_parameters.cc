#include <valsalva/base/exceptions.h>
#include <valsalva/base/parameters.h>
#include <valsalva/image/model_builder.h>
#include <valsalva/scene/scene.h>

#include <deal.II/base/numbers.h>

#include <sstream>

namespace valsalva::image
{
  using namespace dealii;

  void ModelParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Image");
    prm.declare_entry("Source", "file", Patterns::Selection("file|phantom"),
                      "file: a CT image (NIfTI .nii/.nii.gz, NRRD, MetaImage .mha/.mhd, or a folder with one DICOM "
                      "series); phantom: the synthetic aortic root of the tests (landmarks known).");
    prm.declare_entry("File", "", Patterns::Anything(), "The CT image, relative to the working directory.");
    prm.declare_entry("Phantom voxel size", "0.1", Patterns::Double(0), "cm, for Source = phantom.");
    prm.declare_entry("Region of interest margin", "5", Patterns::Double(0),
                      "cm: the image is cropped to the box around the landmarks plus this margin (0: the whole image).");
    prm.leave_subsection();

    prm.enter_subsection("Smoothing");
    prm.declare_entry("Iterations", "5", Patterns::Integer(0),
                      "Curvature anisotropic diffusion steps (edge-preserving, as the paper's pre-processing); 0: none.");
    prm.declare_entry("Conductance", "1", Patterns::Double(0), "Smaller keeps weaker edges.");
    prm.leave_subsection();

    prm.enter_subsection("Segmentation");
    prm.declare_entry("Seed", "annulus", Patterns::Anything(),
                      "A point in the contrast-filled lumen, x, y, z in cm in the image's (LPS) frame, or 'annulus': "
                      "the annulus landmark's centre.");
    prm.declare_entry("Intensity window", "200, 800", Patterns::Anything(),
                      "Lower, upper HU of the contrast-filled blood.");
    prm.declare_entry("Level set iterations", "100", Patterns::Integer(0),
                      "Active-contour refinement (ITK's threshold level set, like ITK-SNAP's); 0: none.");
    prm.declare_entry("Curvature weight", "1", Patterns::Double(0),
                      "Smoothness of the level set against the intensity window (weight 1).");
    prm.leave_subsection();

    prm.enter_subsection("Landmarks");
    prm.declare_entry("Annulus mask", "", Patterns::Anything(),
                      "A mask image of the annulus on the CT's grid: its fitted plane gives the centre and normal.");
    prm.declare_entry("Sinotubular junction mask", "", Patterns::Anything(), "The same for the sinotubular junction.");
    prm.declare_entry("Annulus plane", "", Patterns::Anything(),
                      "Without a mask: 'x, y, z; nx, ny, nz' (cm; the normal toward the aorta).");
    prm.declare_entry("Sinotubular junction plane", "", Patterns::Anything(), "Without a mask: as the annulus plane.");
    prm.leave_subsection();

    prm.enter_subsection("Cuts");
    prm.declare_entry("Inlet distance below the annulus", "1", Patterns::Double(0),
                      "cm: the inlet cut (the model's inlet boundary) along the root's axis.");
    prm.declare_entry("Outlet distance above the STJ", "1.5", Patterns::Double(0),
                      "cm along the ascending aorta's centreline: the outlet cut, before the first arch branch.");
    prm.leave_subsection();

    prm.enter_subsection("Wall");
    prm.declare_entry("Thickness", "0.15", Patterns::Double(0), "cm.");
    prm.declare_entry("Cells around", "48", Patterns::Integer(8), "Hexahedra around the circumference.");
    prm.declare_entry("Cell length", "0.15", Patterns::Double(0), "cm along the axis (also the sections' spacing).");
    prm.declare_entry("Cells through the thickness", "1", Patterns::Integer(1), "");
    prm.leave_subsection();

    prm.enter_subsection("Leaflets");
    prm.declare_entry("Commissure angles", "", Patterns::Anything(),
                      "Empty: each leaflet faces a sinus lobe found in the image. Or three angles of the leaflets' "
                      "centres, degrees in the root's frame (the summary reports the frame's e1).");
    prm.declare_entry("Height fraction", "0.9", Patterns::Double(0, 1),
                      "Commissure height (free edge) over the annulus-to-STJ height.");
    prm.declare_entry("Belly fraction", "0.15", Patterns::Double(0, 1), "Belly depth over the commissure height.");
    prm.declare_entry("Thickness", "0.05", Patterns::Double(0), "cm.");
    prm.declare_entry("Half angle", "59.7", Patterns::Double(0, 60),
                      "Degrees: half each leaflet's sector (below 60: neighbouring free edges lie side by side).");
    prm.declare_entry("Clearance", "0.03", Patterns::Double(0, 0.5),
                      "The attachment lies this fraction of the local radius inside the wall's inner surface.");
    prm.declare_entry("Cells", "12, 8, 2", Patterns::Anything(),
                      "Hexahedra across, up and through each leaflet (each becomes 6 tetrahedra); across even.");
    prm.declare_entry("Radius modes", "4", Patterns::Integer(0),
                      "The leaflets follow the root's radius with each section's Fourier modes above this one "
                      "removed (and C1 between sections), which takes out the segmentation's noise and the kinks "
                      "of interpolating the rays; below half Wall/Cells around. 0: the rays as sampled (linear), "
                      "whose kinks fold fine leaflet meshes.");
    prm.declare_entry("Commissure grading", "0.75", Patterns::Double(0, 1),
                      "0: cells equally spaced across each leaflet; up to 1: narrower toward the commissures "
                      "(sigma -> (1 - g) sigma + g sin(pi sigma / 2)), where uniform cells are long and flat and "
                      "split into sliver tetrahedra.");
    prm.declare_entry("Free edge opening", "0", Patterns::Double(0, 0.8),
                      "0: the leaflets are meshed closed, their free edges running to the axis and touching their "
                      "neighbours'. a in (0, 0.8]: each free edge moved the fraction a of the way to the arc along "
                      "the wall between its commissures, so the stress-free leaflets stand partly open, their free "
                      "edges apart.");
    prm.leave_subsection();

    prm.enter_subsection("Output");
    prm.declare_entry("Folder", "output/model", Patterns::Anything(), "Created if needed.");
    prm.declare_entry("Pictures", "true", Patterns::Bool(), "PNG slices of the model in the CT.");
    prm.declare_entry("Frame", "root", Patterns::Selection("root|image"),
                      "Coordinates of the written meshes: root (origin at the annulus centre, z along the root's "
                      "axis toward the aorta, x along the sections' e1: the frame of a simulation box around the "
                      "root) or image (the CT's LPS frame). cm either way.");
    prm.leave_subsection();
  }

  namespace
  {
    std::vector<double> numbers_of(const std::string &entry, const std::string &value, const unsigned int count)
    {
      std::vector<double> result;
      for (const auto &piece : split_and_trim(value, ','))
        try
          {
            std::size_t used = 0;
            result.push_back(std::stod(piece, &used));
            AssertThrow(used == piece.size(), ExcInvalidEntry(entry, value, "numbers separated by commas"));
          }
        catch (std::logic_error &)
          {
            AssertThrow(false, ExcInvalidEntry(entry, value, "numbers separated by commas"));
          }
      AssertThrow(result.size() == count,
                  ExcInvalidEntry(entry, value, "give " + std::to_string(count) + " numbers separated by commas"));
      return result;
    }
  } // namespace

  void ModelParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Image");
    image_source  = prm.get("Source");
    image_file    = prm.get("File");
    region_margin = prm.get_double("Region of interest margin");
    phantom_voxel_size = get_positive(prm, "Phantom voxel size", "Image");
    if (image_source == "file")
      check_readable_file("Image/File", image_file);
    prm.leave_subsection();

    prm.enter_subsection("Smoothing");
    smoothing_iterations  = prm.get_integer("Iterations");
    smoothing_conductance = get_positive(prm, "Conductance", "Smoothing");
    prm.leave_subsection();

    prm.enter_subsection("Segmentation");
    if (prm.get("Seed") != "annulus")
      {
        const auto x = numbers_of("Segmentation/Seed", prm.get("Seed"), 3);
        seed         = Point<3>(x[0], x[1], x[2]);
      }
    const auto window = numbers_of("Segmentation/Intensity window", prm.get("Intensity window"), 2);
    window_low        = window[0];
    window_high       = window[1];
    AssertThrow(window_low < window_high,
                ExcInvalidEntry("Segmentation/Intensity window", prm.get("Intensity window"), "the lower bound must be below the upper"));
    level_set.iterations       = prm.get_integer("Level set iterations");
    level_set.curvature_weight = prm.get_double("Curvature weight");
    prm.leave_subsection();

    prm.enter_subsection("Landmarks");
    annulus_mask  = prm.get("Annulus mask");
    stj_mask      = prm.get("Sinotubular junction mask");
    annulus_plane = prm.get("Annulus plane");
    stj_plane     = prm.get("Sinotubular junction plane");
    for (const auto &[name, mask, plane] : {std::tuple{"Annulus", annulus_mask, annulus_plane},
                                            std::tuple{"Sinotubular junction", stj_mask, stj_plane}})
      {
        AssertThrow(mask.empty() != plane.empty() || image_source == "phantom",
                    ExcInvalidEntry(std::string("Landmarks/") + name + " mask", mask,
                                    std::string("give either the mask or the ") + name + " plane (not both, not neither)"));
        if (!mask.empty())
          check_readable_file(std::string("Landmarks/") + name + " mask", mask);
      }
    prm.leave_subsection();

    prm.enter_subsection("Cuts");
    sections.inlet_length  = get_positive(prm, "Inlet distance below the annulus", "Cuts");
    sections.outlet_length = get_positive(prm, "Outlet distance above the STJ", "Cuts", true);
    prm.leave_subsection();

    prm.enter_subsection("Wall");
    wall_thickness          = get_positive(prm, "Thickness", "Wall");
    sections.rays.n_rays    = prm.get_integer("Cells around");
    sections.spacing        = get_positive(prm, "Cell length", "Wall");
    sections.clearance      = wall_thickness;
    wall_layers             = prm.get_integer("Cells through the thickness");
    prm.leave_subsection();

    prm.enter_subsection("Leaflets");
    if (!prm.get("Commissure angles").empty())
      for (const double a : numbers_of("Leaflets/Commissure angles", prm.get("Commissure angles"), 3))
        leaflets.centre_angles.push_back(a * numbers::PI / 180);
    leaflets.height_fraction    = get_positive(prm, "Height fraction", "Leaflets");
    leaflets.belly_fraction     = prm.get_double("Belly fraction");
    leaflets.thickness          = get_positive(prm, "Thickness", "Leaflets");
    leaflets.half_angle_degrees = get_positive(prm, "Half angle", "Leaflets");
    leaflets.clearance          = prm.get_double("Clearance");
    const auto cells            = numbers_of("Leaflets/Cells", prm.get("Cells"), 3);
    AssertThrow(cells[0] >= 2 && int(cells[0]) % 2 == 0 && cells[1] >= 1 && cells[2] >= 1,
                ExcInvalidEntry("Leaflets/Cells", prm.get("Cells"),
                                "whole numbers: across (even, >= 2), up (>= 1), through (>= 1)"));
    leaflets.cells_across  = cells[0];
    leaflets.cells_up      = cells[1];
    leaflets.cells_through = cells[2];
    leaflets.radius_modes       = prm.get_integer("Radius modes");
    leaflets.commissure_grading = prm.get_double("Commissure grading");
    leaflets.free_edge_opening  = prm.get_double("Free edge opening");
    AssertThrow(2 * leaflets.radius_modes < sections.rays.n_rays,
                ExcInvalidEntry("Leaflets/Radius modes", prm.get("Radius modes"),
                                "a number below half Wall/Cells around (" + std::to_string(sections.rays.n_rays) +
                                "): the sections' rays resolve modes up to " +
                                std::to_string((sections.rays.n_rays - 1) / 2)));
    prm.leave_subsection();

    prm.enter_subsection("Output");
    output_folder = prm.get("Folder");
    pictures      = prm.get_bool("Pictures");
    root_frame    = prm.get("Frame") == "root";
    prm.leave_subsection();
  }

  ModelParameters ModelParameters::read(const std::string &file_name)
  {
    check_readable_file("model file", file_name);
    ParameterHandler prm;
    declare_parameters(prm);
    try
      {
        prm.parse_input(file_name);
      }
    catch (ExceptionBase &e)
      {
        std::ostringstream message;
        e.print_info(message);
        AssertThrow(false, ExcSceneError(explain_parse_error(prm, file_name, message.str())));
      }
    ModelParameters p;
    p.parse_parameters(prm);
    return p;
  }
} // namespace valsalva::image
