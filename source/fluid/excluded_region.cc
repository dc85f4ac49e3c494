#include <valsalva/base/exceptions.h>
#include <valsalva/base/parameters.h>
#include <valsalva/fluid/excluded_region.h>

#include <deal.II/numerics/rtree.h>

namespace valsalva::fluid
{
  using namespace dealii;

  void ExcludedRegionParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Excluded region");
    prm.declare_entry("Part", "", Patterns::Anything(),
                      "A structure part whose surface bounds space that is not blood (the tissue round a "
                      "vessel): the fluid beyond it is held at rest (no-slip). Empty: none.");
    prm.declare_entry("Surface boundary ids", "", Patterns::Anything(),
                      "The part's boundary ids of that surface (the wall's outer surface: 4); the region is "
                      "the side its outward normals point to, up to its rims.");
    prm.declare_entry("Depth tolerance", "0", Patterns::Double(0),
                      "cm. A fluid cell with more than a third of its velocity nodes in the region is held at "
                      "rest whole if none of its nodes lies deeper than this inside the surface (a part's "
                      "thickness is a safe choice: those nodes lie in the part); its few free nodes would test "
                      "the pressure weakly and slow the linear solver 3-4 times. 0: node by node.");
    prm.leave_subsection();
  }

  void ExcludedRegionParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Excluded region");
    part = prm.get("Part");
    const auto ids = parse_boundary_ids("Fluid/Excluded region/Surface boundary ids", prm.get("Surface boundary ids"));
    surface_ids = {ids.begin(), ids.end()};
    depth_tolerance = prm.get_double("Depth tolerance");
    prm.leave_subsection();
    AssertThrow(part.empty() || !surface_ids.empty(),
                ExcInvalidEntry("Fluid/Excluded region/Surface boundary ids", "",
                                "the boundary ids of part " + part + "'s surface that bounds the region (the wall's "
                                "outer surface: 4)"));
  }

  namespace
  {
    /// Normal of a boundary face from its vertices, pointing away from @p cell_centre.
    template <int dim>
    Tensor<1, dim> outward_normal(const typename Triangulation<dim>::face_iterator &face, const Point<dim> &cell_centre)
    {
      Tensor<1, dim> n;
      if constexpr (dim == 2)
        {
          const Tensor<1, 2> t = face->vertex(1) - face->vertex(0);
          n                    = Tensor<1, 2>({-t[1], t[0]});
        }
      else if (face->n_vertices() == 3)
        n = cross_product_3d(face->vertex(1) - face->vertex(0), face->vertex(2) - face->vertex(0));
      else // deal.II's quadrilateral numbering: 0-1 and 2-3 opposite edges, 0 and 3 diagonal
        n = cross_product_3d(face->vertex(3) - face->vertex(0), face->vertex(2) - face->vertex(1));
      n /= n.norm();
      return (face->center() - cell_centre) * n < 0 ? -n : n;
    }
  } // namespace

  template <int dim>
  struct SurfaceExterior<dim>::Tree
  {
    explicit Tree(const std::vector<Point<dim>> &points)
      : rtree(pack_rtree_of_indices(points))
    {}
    /// Indices into the centres (which must not move while the tree lives).
    decltype(pack_rtree_of_indices(std::declval<const std::vector<Point<dim>> &>())) rtree;
  };

  template <int dim>
  SurfaceExterior<dim>::SurfaceExterior(const Triangulation<dim> &mesh, const std::set<types::boundary_id> &ids,
                                        const std::string &entry)
  {
    std::set<types::boundary_id> mesh_ids;
    for (const auto &cell : mesh.active_cell_iterators())
      for (const auto &face : cell->face_iterators())
        if (face->at_boundary())
          {
            mesh_ids.insert(face->boundary_id());
            if (!ids.count(face->boundary_id()))
              continue;
            centres_.push_back(face->center());
            normals_.push_back(outward_normal<dim>(face, cell->center()));
            diameters_.push_back(face->diameter());
          }
    AssertThrow(!centres_.empty(),
                ExcInvalidEntry(entry, format_boundary_ids(ids),
                                "boundary ids that faces of the part's mesh carry (it has " + format_boundary_ids(mesh_ids) + ")"));
    tree_ = std::make_unique<Tree>(centres_);
  }

  template <int dim>
  SurfaceExterior<dim>::~SurfaceExterior() = default;

  template <int dim>
  typename SurfaceExterior<dim>::Location SurfaceExterior<dim>::locate(const Point<dim> &x) const
  {
    std::vector<std::size_t> nearest;
    tree_->rtree.query(boost::geometry::index::nearest(x, 1), std::back_inserter(nearest));
    const std::size_t    f      = nearest[0];
    const Tensor<1, dim> offset = x - centres_[f];
    const double         normal = offset * normals_[f];
    return {normal >= 0 && (offset - normal * normals_[f]).norm() <= diameters_[f], std::max(0.0, -normal)};
  }

  template class SurfaceExterior<2>;
  template class SurfaceExterior<3>;
} // namespace valsalva::fluid
