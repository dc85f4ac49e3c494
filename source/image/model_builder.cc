#include <valsalva/base/exceptions.h>
#include <valsalva/base/parameters.h>
#include <valsalva/image/model_builder.h>
#include <valsalva/image/phantom.h>
#include <valsalva/image/slice_pictures.h>
#include <valsalva/io/mesh_files.h>
#include <valsalva/io/output_files.h>
#include <valsalva/scene/part_output.h>
#include <valsalva/structure/fibres.h>
#include <valsalva/structure/kuhn_split.h>
#include <valsalva/structure/part.h>

#include <deal.II/base/numbers.h>
#include <deal.II/base/timer.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace valsalva::image
{
  using namespace dealii;

  namespace
  {
    std::string place(const ClosureCheck::Place &p)
    {
      std::ostringstream out;
      out << std::fixed << std::setprecision(2) << p.height << " cm above the annulus, " << std::setprecision(0)
          << p.angle * 180 / numbers::PI << " degrees from e1";
      return out.str();
    }

    std::string point_to_string(const Point<3> &x)
    {
      std::ostringstream out;
      out << std::fixed << std::setprecision(3) << "(" << x[0] << ", " << x[1] << ", " << x[2] << ")";
      return out.str();
    }

    RootLandmarks parse_landmarks(const std::string &annulus_plane, const std::string &stj_plane)
    {
      RootLandmarks l;
      for (auto [entry, value, centre, normal] :
           {std::tuple{"Landmarks/Annulus plane", annulus_plane, &l.annulus_centre, &l.annulus_normal},
            std::tuple{"Landmarks/Sinotubular junction plane", stj_plane, &l.stj_centre, &l.stj_normal}})
        {
          const auto points = parse_points<3>(entry, value);
          AssertThrow(points.size() == 2 && points[1].norm() > 0,
                      ExcInvalidEntry(entry, value, "'x, y, z; nx, ny, nz': a centre and a non-zero normal, cm"));
          *centre = points[0];
          *normal = points[1] / points[1].norm();
        }
      const Tensor<1, 3> up = l.stj_centre - l.annulus_centre;
      AssertThrow(up.norm() > 0, ExcInvalidEntry("Landmarks/Sinotubular junction plane", stj_plane,
                                                 "its centre must differ from the annulus's"));
      if (l.annulus_normal * up < 0)
        l.annulus_normal = -l.annulus_normal;
      if (l.stj_normal * up < 0)
        l.stj_normal = -l.stj_normal;
      return l;
    }

    CTVolume read_mask(const std::string &entry, const std::string &file, const CTVolume &image)
    {
      const CTVolume mask = read_ct_volume(entry, file);
      AssertThrow(mask.size == image.size, ExcInvalidEntry(entry, file, "the mask must be on the CT image's voxel grid"));
      return mask;
    }

    /// Signed distances (cm) of the wall's inner vertices from the segmentation's boundary,
    /// for the sections from @p first on (the inlet extension is not segmented lumen).
    std::pair<double, double> wall_to_lumen(const Triangulation<3> &wall, const CTVolume &distance,
                                            const unsigned int n_rays, const unsigned int layers, const unsigned int first)
    {
      double       sum = 0, worst = 0;
      unsigned int n   = 0;
      for (unsigned int v = 0; v < wall.n_vertices(); ++v)
        if (v % (layers + 1) == 0 && v / ((layers + 1) * n_rays) >= first)
          {
            const double d = std::abs(distance.interpolate(wall.get_vertices()[v], 0));
            sum += d;
            worst = std::max(worst, d);
            ++n;
          }
      return {sum / n, worst};
    }

    /// The wall's lumen-side vertices against the phantom's exact surface, below its bend.
    std::pair<double, double> wall_to_phantom(const Triangulation<3> &wall)
    {
      const AorticRootPhantom phantom;
      double                  sum = 0, worst = 0;
      unsigned int            n   = 0;
      for (const auto &face : wall.active_face_iterators())
        if (face->at_boundary() && face->boundary_id() == wall_ids::lumen)
          for (const unsigned int v : face->vertex_indices())
            if (face->vertex(v)[2] >= phantom.annulus_z && face->vertex(v)[2] <= phantom.curvature_start)
              {
                const double e = phantom.radial_surface_distance(face->vertex(v));
                sum += e;
                worst = std::max(worst, e);
                ++n;
              }
      return {sum / n, worst};
    }

    /// Keeps in @p r the figures of the worst leaflet so far.
    void keep_worst(ModelReport &r, const MeshQuality &hexes, const TetrahedralQuality &tets, const bool first)
    {
      if (first || hexes.min_scaled_jacobian < r.leaflet_hex_quality.min_scaled_jacobian)
        r.leaflet_hex_quality = hexes;
      if (first || tets.min_volume_quality < r.leaflet_quality.min_volume_quality)
        r.leaflet_quality = tets;
    }

    /// The numbers of summary.md for scripts (bench/).
    void write_summary_json(const ModelReport &r, const std::string &file_name)
    {
      io::JsonObject seconds;
      double         total = 0;
      for (const auto &[name, value] : r.stage_seconds)
        total += value;
      seconds.set("total", total);
      io::JsonObject json;
      json.set("annulus_diameter", r.root.annulus_diameter)
        .set("sinus_diameter", r.root.sinus_diameter)
        .set("stj_diameter", r.root.stj_diameter)
        .set("root_height", r.root.root_height)
        .set("lumen_volume", r.root.lumen_volume)
        .set("wall_cells", static_cast<long long>(r.wall_cells))
        .set("min_scaled_jacobian", r.wall_quality.min_scaled_jacobian)
        .set("wall_to_lumen_mean", r.wall_to_lumen_mean)
        .set("wall_to_lumen_max", r.wall_to_lumen_max)
        .set("wall_to_exact_mean", r.wall_to_exact_mean)
        .set("wall_to_exact_max", r.wall_to_exact_max)
        .set("leaflet_cells", static_cast<long long>(r.leaflet_cells))
        .set("leaflet_min_scaled_jacobian", r.leaflet_hex_quality.min_scaled_jacobian)
        .set("leaflet_min_volume_quality", r.leaflet_quality.min_volume_quality)
        .set("leaflet_median_volume_quality", r.leaflet_quality.median_volume_quality)
        .set("leaflet_slivers", static_cast<long long>(r.leaflet_quality.slivers))
        .set("open_area_fraction", r.closure.open_area_fraction)
        .set("leaflet_outside_depth", r.closure.outside_depth)
        .set("leaflet_attachment_gap", r.closure.attachment_gap)
        .set("wall_time", seconds);
      json.write(file_name, MPI_COMM_SELF);
    }

    void write_summary(const ModelReport &r, const ModelParameters &p, const RootLandmarks &l, const RootSections &root,
                       const std::string &file_name)
    {
      std::ofstream out(file_name);
      AssertThrow(out, ExcSceneError("Cannot write <" + file_name + ">"));
      const auto &m = r.root;
      out << std::setprecision(4) << "# Model summary\n\n"
          << "Image: " << (p.image_source == "phantom" ? std::string("the synthetic phantom") : p.image_file) << "\n\n"
          << "## Root (cm)\n\n| measure | value | definition |\n|---|---|---|\n"
          << "| annulus diameter | " << m.annulus_diameter << " | area-derived, annulus landmark plane |\n"
          << "| sinus diameter | " << m.sinus_diameter << " | maximal (sinus to commissure), widest root section, "
          << m.sinus_height << " cm above the annulus |\n"
          << "| STJ diameter | " << m.stj_diameter << " | maximal, STJ landmark plane |\n"
          << "| annulus / sinus / STJ area-derived | " << m.annulus_equivalent << " / " << m.sinus_equivalent << " / "
          << m.stj_equivalent << " | 2 sqrt(A / pi) |\n"
          << "| annulus to STJ | " << m.root_height << " | between the landmarks' centres |\n"
          << "| centreline, inlet to outlet cut | " << m.centreline_length << " | |\n"
          << "| lumen volume between the cuts | " << m.lumen_volume << " cm^3 | |\n"
          << "| first sinus lobe | " << m.lobe_angle * 180 / numbers::PI << " deg | from e1 |\n\n"
          << "Meshes in the " << (p.root_frame ? "root's frame (origin at the annulus centre, z along the axis, x along e1)" : "image's LPS frame")
          << ". Root frame: annulus centre " << l.annulus_centre << ", axis " << l.axis() << ", e1 "
          << root.annulus_section().e1 << " (image LPS frame, cm).\n\n"
          << "## Wall (Q1 hexahedra)\n\n"
          << "- " << r.wall_cells << " cells, " << r.wall_vertices << " vertices, volume " << r.wall_volume
          << " cm^3, thickness " << p.wall_thickness << " cm\n"
          << "- minimum scaled Jacobian " << r.wall_quality.min_scaled_jacobian << ", inverted cells "
          << r.wall_quality.inverted_cells << " (the worst cell at " << r.wall_quality.worst_cell_centre << ", "
          << (r.wall_quality.worst_cell_centre - l.annulus_centre) * l.axis() << " cm along the axis from the annulus)\n"
          << "- inner surface to the segmented lumen's boundary: mean " << r.wall_to_lumen_mean << " cm, max "
          << r.wall_to_lumen_max << " cm (annulus to outlet; the inlet is a straight extension)\n";
      if (p.image_source == "phantom")
        out << "- inner surface to the phantom's exact lumen surface (annulus to the bend): mean " << r.wall_to_exact_mean
            << " cm, max " << r.wall_to_exact_max << " cm\n";
      out
          << "- boundary ids: 1 inlet cut, 2 outlet cut, 3 lumen surface, 4 outer surface\n\n"
          << "## Leaflets (P2 tetrahedra, Poisson fibres)\n\n"
          << "- each " << r.leaflet_cells << " cells, " << r.leaflet_dofs << " DoFs\n"
          << "- hexahedra before the split into tetrahedra: minimum scaled Jacobian "
          << r.leaflet_hex_quality.min_scaled_jacobian << " (worst leaflet)\n"
          << "- tetrahedra: volume quality 6 sqrt(2) V / l_rms^3 (1 regular) minimum "
          << r.leaflet_quality.min_volume_quality << " (worst leaflet, at " << r.leaflet_quality.worst_cell_centre
          << "), median " << r.leaflet_quality.median_volume_quality << "; " << r.leaflet_quality.slivers
          << " slivers below " << TetrahedralQuality::sliver_threshold << "\n";
      if (p.leaflets.free_edge_opening > 0)
        out << "- valve as meshed (free edge opening " << p.leaflets.free_edge_opening << ")";
      else
        out << "- closed valve";
      out << ": projected open area " << 100 * r.closure.open_area_fraction << " % of the orifice ("
          << r.closure.orifice_area << " cm^2)\n"
          << "- vertices inside the segmented lumen: " << 100 * r.closure.inside_fraction << " %, the others at most "
          << r.closure.outside_depth << " cm outside (" << place(r.closure.deepest_outside)
          << "); attachment to the wall's inner surface at most " << r.closure.attachment_gap << " cm ("
          << place(r.closure.widest_gap) << ")\n"
          << "- boundary ids: 1 attachment, 2 free edge, 3 ventricular face, 4 aortic face, 5 commissure ends\n\n"
          << "## Time (s)\n\n";
      double total = 0;
      for (const auto &[name, seconds] : r.stage_seconds)
        {
          out << "- " << name << ": " << seconds << "\n";
          total += seconds;
        }
      out << "- total: " << total << "\n";
    }
  } // namespace

  ModelReport build_model(const ModelParameters &p, std::ostream &log)
  {
    ModelReport report;
    Timer       timer;
    auto        stage = [&](const std::string &name) {
      report.stage_seconds.emplace_back(name, timer.wall_time());
      log << "  " << std::left << std::setw(34) << name << std::right << std::fixed << std::setprecision(1)
          << timer.wall_time() << " s" << std::defaultfloat << std::endl;
      timer.restart();
    };
    std::filesystem::create_directories(p.output_folder);
    const std::string folder = p.output_folder + "/";

    // Image and landmarks.
    CTVolume      image;
    RootLandmarks landmarks;
    if (p.image_source == "phantom")
      {
        AorticRootPhantom phantom;
        phantom.spacing          = p.phantom_voxel_size;
        image                    = phantom.make_volume();
        landmarks.annulus_centre = phantom.centre(phantom.annulus_z);
        landmarks.stj_centre     = phantom.centre(phantom.stj_z);
        landmarks.annulus_normal = landmarks.stj_normal = Tensor<1, 3>({0, 0, 1});
      }
    else
      {
        image     = read_ct_volume("Image/File", p.image_file);
        landmarks = p.annulus_mask.empty() ?
                      parse_landmarks(p.annulus_plane, p.stj_plane) :
                      RootLandmarks::from_masks(read_mask("Landmarks/Annulus mask", p.annulus_mask, image),
                                                read_mask("Landmarks/Sinotubular junction mask", p.stj_mask, image));
      }
    if (p.region_margin > 0)
      image = crop_around(image, {landmarks.annulus_centre, landmarks.stj_centre},
                          p.region_margin + p.sections.outlet_length);
    stage("image read (" + std::to_string(image.size[0]) + " x " + std::to_string(image.size[1]) + " x " +
          std::to_string(image.size[2]) + ")");

    // Segmentation.
    const CTVolume smooth = smooth_edge_preserving(image, p.smoothing_iterations, p.smoothing_conductance);
    stage("anisotropic diffusion");
    const Point<3> seed  = p.seed ? *p.seed : landmarks.annulus_centre;
    LabelVolume    lumen = segment_lumen(smooth, seed, p.window_low, p.window_high, "Segmentation");
    lumen                = refine_with_level_set(smooth, lumen, p.window_low, p.window_high, p.level_set);
    keep_seed_component(lumen, seed_voxel(smooth, seed, "Segmentation/Seed"));
    stage("segmentation and level set");

    // Sections, measurements, wall.
    const LumenIndicator indicator(smooth, lumen);
    const RootSections   root = build_root_sections(indicator, landmarks, p.sections);
    report.root               = measure_root(indicator, landmarks, root, p.sections.rays);
    Triangulation<3> wall;
    make_wall_mesh(wall, root.sections, p.wall_thickness, p.wall_layers);
    report.wall_quality  = hexahedral_quality(wall);
    report.wall_cells    = wall.n_active_cells();
    report.wall_vertices = wall.n_vertices();
    report.wall_volume   = GridTools::volume(wall);
    AssertThrow(report.wall_quality.inverted_cells == 0,
                ExcSceneError(std::to_string(report.wall_quality.inverted_cells) +
                              " wall cells are inverted: use a longer Wall/Cell length or a thinner wall"));
    const CTVolume distance = signed_distance(smooth, lumen);
    std::tie(report.wall_to_lumen_mean, report.wall_to_lumen_max) =
      wall_to_lumen(wall, distance, p.sections.rays.n_rays, p.wall_layers, root.annulus);
    if (p.image_source == "phantom")
      std::tie(report.wall_to_exact_mean, report.wall_to_exact_max) = wall_to_phantom(wall);
    stage("sections and wall mesh");

    // Leaflets.
    const RootLeaflets leaflets = make_root_leaflets(root, report.root, p.leaflets);
    report.closure              = check_closure(root, leaflets, distance, p.leaflets.clearance);
    stage("leaflets");

    // Files, in the root's frame if asked: x along e1, z along the axis, origin at the annulus.
    const LumenSection &frame = root.annulus_section();
    auto to_output_frame = [&](Triangulation<3> &mesh) {
      if (p.root_frame)
        GridTools::transform(
          [&](const Point<3> &x) {
            const Tensor<1, 3> d = x - frame.centre;
            return Point<3>(d * frame.e1, d * frame.e2, d * frame.normal);
          },
          mesh);
    };
    Triangulation<3> wall_out;
    wall_out.copy_triangulation(wall);
    to_output_frame(wall_out);
    io::write_msh(wall_out, folder + "wall.msh");
    io::write_vtu(wall_out, folder + "wall.vtu");
    report.lumen_surface_area = io::write_stl(wall_out, {wall_ids::lumen}, "lumen", folder + "lumen.stl");
    report.files              = {"wall.msh", "wall.vtu", "lumen.stl"};
    {
      CTVolume labels = smooth;
      for (std::size_t v = 0; v < labels.values.size(); ++v)
        labels.values[v] = lumen.labels[v];
      write_ct_volume(labels, folder + "lumen.nii.gz");
      report.files.push_back("lumen.nii.gz");
    }
    for (unsigned int k = 0; k < 3; ++k)
      {
        const std::string name = "leaflet-" + std::to_string(k + 1);
        Triangulation<3>  hexes, tets;
        hexes.copy_triangulation(*leaflets.meshes[k]);
        to_output_frame(hexes);
        structure::split_into_kuhn_tetrahedra(hexes, tets);
        const MeshQuality        hex_quality = hexahedral_quality(hexes);
        const TetrahedralQuality tet_quality = tetrahedral_quality(tets);
        AssertThrow(hex_quality.inverted_cells == 0 && tet_quality.inverted_cells == 0,
                    ExcSceneError(name + " has " + std::to_string(hex_quality.inverted_cells) + " inverted hexahedra and " +
                                  std::to_string(tet_quality.inverted_cells) +
                                  " inverted tetrahedra (the worst hexahedron at " + point_to_string(hex_quality.worst_cell_centre) +
                                  ", the worst tetrahedron at " + point_to_string(tet_quality.worst_cell_centre) + " cm, " +
                                  (p.root_frame ? "root" : "image") + " frame)" +
                                  ": use fewer Leaflets/Cells, a thinner Leaflets/Thickness, fewer Leaflets/Radius "
                                  "modes (a smoother root radius for the leaflets to follow; 0 follows the rays as "
                                  "sampled, whose kinks and noise fold fine leaflet meshes) or more Leaflets/Commissure "
                                  "grading"));
        keep_worst(report, hex_quality, tet_quality, k == 0);
        io::write_msh(tets, folder + name + ".msh");
        // Read back as the simulator does: a P2 part with the Poisson fibres.
        structure::PartDiscretisation d;
        d.element        = "P2";
        d.mesh.source    = "file";
        d.mesh.file_name = folder + name + ".msh";
        d.mesh.path      = "Leaflets";
        const structure::Part<3>       part(name, d, MPI_COMM_SELF);
        const structure::FibreField<3> fibres(part, structure::FibreParameters::idealised_leaflet());
        structure::CellQuantities      reference; // the reference state: J = 1, stretch 1, no stress
        reference.jacobian.reinit(part.triangulation().n_active_cells());
        reference.jacobian = 1;
        reference.fibre_stretch = reference.jacobian;
        reference.von_mises_kPa.reinit(part.triangulation().n_active_cells());
        io::PvdRecord record(folder + name + ".pvd", MPI_COMM_SELF);
        write_part_fields(part, fibres, reference, p.output_folder, 0, 0.0, false, record);
        report.leaflet_cells = part.triangulation().n_active_cells();
        report.leaflet_dofs  = part.n_dofs();
        report.files.push_back(name + ".msh");
        report.files.push_back(name + ".pvd");
      }
    stage("meshes, fibres and files");

    if (p.pictures)
      {
        std::vector<PictureLayer> layers = {mesh_layer(wall, {{230, 40, 40}})};
        for (const auto &mesh : leaflets.meshes)
          layers.push_back(mesh_layer(*mesh, {{255, 220, 0}}, 4));
        for (const auto &file : write_slice_pictures(image, lumen, landmarks.annulus_centre + 0.5 * report.root.root_height * landmarks.axis(),
                                                     layers, folder + "model", PictureSettings()))
          report.files.push_back(std::filesystem::path(file).filename());
        stage("pictures");
      }
    write_summary(report, p, landmarks, root, folder + "summary.md");
    write_summary_json(report, folder + "summary.json");
    report.files.push_back("summary.md");
    report.files.push_back("summary.json");
    return report;
  }
} // namespace valsalva::image
