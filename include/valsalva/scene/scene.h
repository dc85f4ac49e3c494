#pragma once
/**
 * A scene: one .prm file that says which effects a run has and how each is set up.
 * The file is read in two passes: the first learns which boundary ids have conditions (so
 * that their subsections can be declared), the second reads everything strictly, so that
 * any misspelled or unknown entry is an error that names the line and the entry.
 */
#include <valsalva/structure/structure_parameters.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/types.h>

#include <iosfwd>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace valsalva
{
  /// Effects a scene can switch on. Only those named in "Scene/Effects" are built.
  const std::vector<std::string> &known_effects();
  /// Effects that this version of Valsalva can run.
  const std::vector<std::string> &available_effects();

  struct SceneParameters
  {
    unsigned int          dimension = 2;
    std::set<std::string> effects;
    std::string           output_directory;
    std::string           description;
    std::string           model_file; ///< valsalva-model file built first if its output is missing

    bool         steady     = false;
    double       time_step  = 0;
    double       start_time = 0;
    double       end_time   = 0;

    unsigned int field_output_interval = 0;
    unsigned int progress_interval     = 10;

    static void declare_parameters(dealii::ParameterHandler &prm);
    void        parse_parameters(dealii::ParameterHandler &prm);
    bool        has(const std::string &effect) const { return effects.count(effect) == 1; }
  };

  /// A clearer message for a ParameterHandler parse error of @p filename: for an unknown entry
  /// or subsection, the subsection it was in, the valid names there and the closest one.
  std::string explain_parse_error(const dealii::ParameterHandler &prm, const std::string &filename,
                                  const std::string &message);

  /// The entries that decide which subsections a scene declares (read in passes until they settle).
  struct SceneKeys
  {
    std::vector<dealii::types::boundary_id> fluid_boundary_ids, circulation_ids;
    structure::StructureKeys                structure;
    bool operator==(const SceneKeys &other) const
    {
      return fluid_boundary_ids == other.fluid_boundary_ids && circulation_ids == other.circulation_ids &&
             structure == other.structure;
    }
  };

  class Scene
  {
  public:
    /// The default scene (every entry at its default), for --print-parameters.
    Scene();
    /// Reads and validates @p filename; throws with a message naming file, line and entry.
    explicit Scene(const std::string &filename);

    /// Declares every entry of every effect, with the subsections that @p keys ask for.
    static void declare_parameters(dealii::ParameterHandler &prm, const SceneKeys &keys);

    dealii::ParameterHandler &prm() { return *prm_; }
    const SceneParameters    &parameters() const { return parameters_; }
    const structure::StructureParameters &structure() const { return structure_; }
    const std::string        &filename() const { return filename_; }
    /// The complete documented parameter file with this scene's values.
    void print_parameters(std::ostream &out) const;

  private:
    std::string                               filename_;
    std::unique_ptr<dealii::ParameterHandler> prm_;
    SceneParameters                           parameters_;
    structure::StructureParameters            structure_;
  };
} // namespace valsalva
