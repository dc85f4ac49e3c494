#pragma once
/**
 * The "Structure" section of a scene: the list of parts and, per part, a subsection
 * "Part NAME" with its discretisation and mesh, its materials ("Material ids" and one
 * "Material N" subsection each), its fibres and its boundary conditions ("Boundary ids" and one
 * "Boundary N" subsection each), plus the quasi-static solver. Which subsections exist depends
 * on entries (part names, ids), so the scene reads the file in passes until these keys settle.
 */
#include <valsalva/structure/fibres.h>
#include <valsalva/structure/materials.h>
#include <valsalva/structure/part.h>
#include <valsalva/structure/part_boundary_conditions.h>
#include <valsalva/structure/quasi_static_solver.h>

#include <deal.II/base/parameter_handler.h>

#include <map>
#include <string>
#include <vector>

namespace valsalva::structure
{
  /// The entries that decide which subsections are declared.
  struct PartKeys
  {
    std::vector<dealii::types::material_id> material_ids;
    std::vector<dealii::types::boundary_id> boundary_ids;
    bool operator==(const PartKeys &other) const
    {
      return material_ids == other.material_ids && boundary_ids == other.boundary_ids;
    }
  };
  using StructureKeys = std::vector<std::pair<std::string, PartKeys>>;

  struct PartParameters
  {
    std::string                                        name;
    PartDiscretisation                                 discretisation;
    std::map<dealii::types::material_id, MaterialParameters> materials;
    FibreParameters                                    fibres;
    PartBoundaryConditions                             conditions;
    /// d at the start of a coupled run (cm, "dx; dy[; dz]" in x, y, z); empty: zero.
    std::string                                        initial_displacement;
    /// The number of Driessen parameter sets this part sweeps over (1 without a sweep).
    unsigned int n_parameter_sets() const;
    /// The part's materials for run @p run of the sweep.
    MaterialMap build_materials(const unsigned int run) const;
    /// The name of run @p run ("fresh", ...; "default" without Driessen materials).
    std::string parameter_set_name(const unsigned int run) const;
  };

  struct StructureParameters
  {
    std::vector<PartParameters> parts;
    QuasiStaticParameters       solver;

    static void          declare_parameters(dealii::ParameterHandler &prm, const StructureKeys &keys);
    /// The keys as far as the declarations of @p keys let @p prm read them.
    static StructureKeys read_keys(dealii::ParameterHandler &prm, const StructureKeys &keys);
    void                 parse_parameters(dealii::ParameterHandler &prm);
    /// Runs of a sweep over parameter sets: the same for every part (or 1).
    unsigned int n_runs() const;
  };
} // namespace valsalva::structure
