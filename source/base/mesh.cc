#include <valsalva/base/exceptions.h>
#include <valsalva/base/parameters.h>
#include <valsalva/base/mesh.h>

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/function_parser.h>
#include <deal.II/distributed/tria_base.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/grid_tools.h>

#include <limits>

#include <fstream>

namespace valsalva
{
  using namespace dealii;

  void MeshParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.declare_entry("Source",
                      "generator",
                      Patterns::Selection("generator|file"),
                      "Where the mesh comes from: a deal.II GridGenerator function, or a file.");
    prm.declare_entry("Generator",
                      "hyper_cube",
                      Patterns::Anything(),
                      "Name of a deal.II GridGenerator function, e.g. hyper_rectangle, "
                      "subdivided_hyper_rectangle, channel_with_cylinder, cylinder, hyper_ball.");
    prm.declare_entry("Generator arguments",
                      "0 : 1 : true",
                      Patterns::Anything(),
                      "All arguments of the generator function, as deal.II's "
                      "generate_from_name_and_arguments() expects them: ':' between arguments, "
                      "',' between the coordinates of a point. Use colorize = true to get "
                      "distinct boundary ids. Lengths in cm.");
    prm.declare_entry("File",
                      "",
                      Patterns::Anything(),
                      "Mesh file for Source = file: Gmsh (.msh), VTK (.vtk) or UCD (.ucd, .inp), "
                      "with boundary ids; relative to the directory the program runs in.");
    prm.declare_entry("Scale",
                      "1",
                      Patterns::Double(0),
                      "Factor applied to all coordinates after reading (e.g. 0.1 for a mesh in mm).");
    prm.declare_entry("Global refinements",
                      "0",
                      Patterns::Integer(0, 20),
                      "Number of uniform refinements of the coarse mesh.");
    prm.declare_entry("Transformation",
                      "",
                      Patterns::Anything(),
                      "Maps every vertex of the coarse mesh, after the scaling and the boundary id "
                      "regions (which are thus in the untransformed coordinates) and before the global "
                      "refinements: one expression per coordinate, separated by ';', in x, y (, z) "
                      "(constant: pi), e.g. x; y + 0.5*sin(pi*x)^2 bulges a strip. Empty: none.");
    prm.declare_entry("Boundary id regions",
                      "",
                      Patterns::Anything(),
                      "Re-assigns boundary ids by region, to split a generated boundary (e.g. a flux "
                      "measured over part of an outlet): 'id : corner : opposite corner' per box, boxes "
                      "separated by ';', coordinates by ','. Coarse boundary faces whose centre lies in "
                      "a box get its id (later boxes win); applied before the global refinements, so the "
                      "coarse faces must follow the boxes' edges. Empty: the ids of the generator or file.");
  }

  void MeshParameters::parse_parameters(ParameterHandler &prm, const std::string &path)
  {
    this->path          = path;
    source              = prm.get("Source");
    generator_name      = prm.get("Generator");
    generator_arguments = prm.get("Generator arguments");
    file_name           = prm.get("File");
    scale               = prm.get_double("Scale");
    global_refinements  = prm.get_integer("Global refinements");
    boundary_id_regions = prm.get("Boundary id regions");
    transformation      = prm.get("Transformation");
    check_positive(path + "/Scale", scale);
    if (source == "file")
      check_readable_file(path + "/File", file_name);
  }

  namespace
  {
    std::string extension_of(const std::string &file_name)
    {
      const auto dot = file_name.rfind('.');
      return dot == std::string::npos ? "" : file_name.substr(dot + 1);
    }
  } // namespace

  namespace
  {
    template <int dim>
    void assign_boundary_id_regions(Triangulation<dim> &tria, const MeshParameters &parameters)
    {
      const std::string entry = parameters.path + "/Boundary id regions";
      for (const auto &region : split_and_trim(parameters.boundary_id_regions, ';'))
        {
          const auto pieces = split_and_trim(region, ':');
          AssertThrow(pieces.size() == 3,
                      ExcInvalidEntry(entry, parameters.boundary_id_regions,
                                      "each region is 'id : corner : opposite corner', regions separated by ';'"));
          const auto ids     = parse_boundary_ids(entry, pieces[0]);
          const auto corners = parse_points<dim>(entry, pieces[1] + ";" + pieces[2]);
          AssertThrow(ids.size() == 1, ExcInvalidEntry(entry, region, "give one boundary id per region"));
          Point<dim> lower, upper;
          for (unsigned int d = 0; d < dim; ++d)
            {
              lower[d] = std::min(corners[0][d], corners[1][d]);
              upper[d] = std::max(corners[0][d], corners[1][d]);
            }
          const BoundingBox<dim> box(std::make_pair(lower, upper));
          unsigned int           faces = 0;
          for (const auto &cell : tria.active_cell_iterators())
            for (const auto &face : cell->face_iterators())
              if (face->at_boundary() && box.point_inside(face->center(), 1e-10))
                {
                  face->set_boundary_id(ids[0]);
                  ++faces;
                }
          AssertThrow(faces > 0, ExcInvalidEntry(entry, region, "no boundary face of the coarse mesh has its centre in this box"));
        }
    }
  } // namespace

  namespace
  {
    /// Moves every vertex of @p tria by the scene's Transformation expressions.
    template <int dim>
    void transform_vertices(Triangulation<dim> &tria, const MeshParameters &parameters)
    {
      const std::string entry  = parameters.path + "/Transformation";
      const auto        pieces = Utilities::split_string_list(parameters.transformation, ';');
      const std::string variables = dim == 2 ? "x,y" : "x,y,z";
      AssertThrow(pieces.size() == dim,
                  ExcInvalidEntry(entry, parameters.transformation,
                                  "give " + std::to_string(dim) + " expressions separated by ';', in " + variables));
      FunctionParser<dim> map(dim);
      try
        {
          map.initialize(variables, pieces, {{"pi", numbers::PI}});
          Vector<double> values(dim); // muParser reports unknown names only when evaluated
          map.vector_value(Point<dim>(), values);
        }
      catch (...)
        {
          AssertThrow(false, ExcInvalidEntry(entry, parameters.transformation,
                                             "it is not a valid expression in " + variables + " (constant: pi)"));
        }
      GridTools::transform(
        [&map](const Point<dim> &p) {
          Point<dim> q;
          for (unsigned int d = 0; d < dim; ++d)
            q[d] = map.value(p, d);
          return q;
        },
        tria);
    }
  } // namespace

  template <int dim>
  void create_mesh(Triangulation<dim> &tria, const MeshParameters &parameters)
  {
    if (parameters.source == "generator")
      {
        try
          {
            GridGenerator::generate_from_name_and_arguments(tria,
                                                            parameters.generator_name,
                                                            parameters.generator_arguments);
          }
        catch (ExceptionBase &e)
          {
            std::ostringstream reason;
            e.print_info(reason);
            AssertThrow(false,
                        ExcInvalidEntry(parameters.path + "/Generator, " + parameters.path + "/Generator arguments",
                                        parameters.generator_name + "(" +
                                          parameters.generator_arguments + ")",
                                        "deal.II could not build this mesh in " +
                                          std::to_string(dim) + "d: " + reason.str()));
          }
      }
    else
      {
        const std::string extension = extension_of(parameters.file_name);
        GridIn<dim>       grid_in(tria);
        std::ifstream     in(parameters.file_name);
        AssertThrow(in.good(), ExcMissingFile(parameters.path + "/File", parameters.file_name));
        try
          {
            if (extension == "msh")
              grid_in.read_msh(in);
            else if (extension == "vtk")
              grid_in.read_vtk(in);
            else if (extension == "ucd" || extension == "inp")
              grid_in.read_ucd(in);
            else
              AssertThrow(false,
                          ExcInvalidEntry(parameters.path + "/File",
                                          parameters.file_name,
                                          "the file must end in .msh (Gmsh), .vtk or .ucd/.inp"));
          }
        catch (ExcInvalidEntry &)
          {
            throw;
          }
        catch (ExceptionBase &e)
          {
            std::ostringstream reason;
            e.print_info(reason);
            AssertThrow(false,
                        ExcInvalidEntry(parameters.path + "/File",
                                        parameters.file_name,
                                        "deal.II could not read it as a " + std::to_string(dim) +
                                          "d mesh: " + reason.str()));
          }
      }
    if (parameters.scale != 1.0)
      GridTools::scale(parameters.scale, tria);
    assign_boundary_id_regions(tria, parameters);
    if (!parameters.transformation.empty())
      transform_vertices(tria, parameters);
    tria.refine_global(parameters.global_refinements);
  }

  template <int dim>
  std::set<types::boundary_id> collect_boundary_ids(const Triangulation<dim> &tria)
  {
    std::set<types::boundary_id> ids;
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const auto &face : cell->face_iterators())
          if (face->at_boundary())
            ids.insert(face->boundary_id());
    const MPI_Comm comm = tria.get_communicator();
    if (Utilities::MPI::n_mpi_processes(comm) > 1)
      {
        std::vector<types::boundary_id> local(ids.begin(), ids.end());
        for (const auto &rank_ids : Utilities::MPI::all_gather(comm, local))
          ids.insert(rank_ids.begin(), rank_ids.end());
      }
    return ids;
  }

  template <int dim>
  double shortest_cell_edge(const Triangulation<dim> &tria)
  {
    double shortest = std::numeric_limits<double>::max();
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned())
        shortest = std::min(shortest, cell->minimum_vertex_distance());
    return Utilities::MPI::min(shortest, tria.get_communicator());
  }

  template void create_mesh<2>(Triangulation<2> &, const MeshParameters &);
  template void create_mesh<3>(Triangulation<3> &, const MeshParameters &);
  template double shortest_cell_edge<2>(const Triangulation<2> &);
  template double shortest_cell_edge<3>(const Triangulation<3> &);
  template std::set<types::boundary_id> collect_boundary_ids<2>(const Triangulation<2> &);
  template std::set<types::boundary_id> collect_boundary_ids<3>(const Triangulation<3> &);
} // namespace valsalva
