#pragma once
/**
 * The model build of `valsalva-model MODEL.prm`: CT image -> edge-preserving smoothing ->
 * seeded segmentation and level-set refinement -> lumen sections between the inlet and outlet
 * cuts -> vessel wall (Q1 hexahedra) and three leaflets (P2 tetrahedra with Poisson fibres) ->
 * files: wall.msh/.vtu, leaflet-K.msh and leaflet-K fibre fields (.pvtu), lumen.stl,
 * lumen.nii.gz, summary.md, and PNG pictures of the model over axial, coronal and sagittal
 * slices. Each stage reports its wall time.
 */
#include <valsalva/image/aortic_root.h>
#include <valsalva/image/filters.h>
#include <valsalva/image/root_leaflets.h>
#include <valsalva/image/wall_mesh.h>

#include <deal.II/base/parameter_handler.h>

#include <iosfwd>
#include <map>
#include <optional>
#include <string>

namespace valsalva::image
{
  struct ModelParameters
  {
    std::string image_source = "file"; ///< file or phantom (the synthetic root, for tests)
    std::string image_file;
    double      region_margin = 5; ///< cm around the landmarks; 0: the whole image
    double      phantom_voxel_size = 0.1; ///< cm, for Source = phantom

    unsigned int smoothing_iterations = 5;
    double       smoothing_conductance = 1;

    std::optional<dealii::Point<3>> seed; ///< empty: the annulus centre
    double                          window_low = 200, window_high = 800;
    LevelSetParameters              level_set;

    std::string annulus_mask, stj_mask; ///< empty: the planes below
    std::string annulus_plane, stj_plane;

    RootSectionSettings sections;
    double              wall_thickness = 0.15;
    unsigned int        wall_layers    = 1;
    RootLeafletSettings leaflets;

    std::string output_folder = "output/model";
    bool        pictures      = true;
    bool        root_frame    = true; ///< meshes written in the root's frame (else the image's)

    static void declare_parameters(dealii::ParameterHandler &prm);
    void        parse_parameters(dealii::ParameterHandler &prm);
    /// Reads a model file (errors name the line, the entry and what is valid).
    static ModelParameters read(const std::string &file_name);
  };

  /// What a build measured and wrote.
  struct ModelReport
  {
    RootMeasurements                     root;
    MeshQuality                          wall_quality;
    double                               wall_to_lumen_mean = 0, wall_to_lumen_max = 0; ///< cm, root and aorta
    /// For the phantom: the wall's inner surface to the exact lumen surface below the bend, cm.
    double                               wall_to_exact_mean = 0, wall_to_exact_max = 0;
    unsigned int                         wall_cells = 0, wall_vertices = 0;
    unsigned int                         leaflet_cells = 0, leaflet_dofs = 0; ///< each leaflet, P2 tetrahedra
    MeshQuality                          leaflet_hex_quality; ///< the worst leaflet's hexahedra before the split
    TetrahedralQuality                   leaflet_quality;     ///< the tetrahedra of the leaflet with the worst one
    ClosureCheck                         closure;
    double                               wall_volume = 0, lumen_surface_area = 0;
    std::vector<std::pair<std::string, double>> stage_seconds;
    std::vector<std::string>             files;
  };

  /// Runs the build, writing into the output folder; progress lines go to @p log.
  ModelReport build_model(const ModelParameters &parameters, std::ostream &log);

  /// The `valsalva-model` command line: 0 on success, 1 with a message on @p err.
  int run_model_command_line(const std::vector<std::string> &arguments, std::ostream &out, std::ostream &err);
} // namespace valsalva::image
