#pragma once
/**
 * Helpers for reading and validating .prm entries. Each check that fails throws an
 * ExcInvalidEntry naming the entry (with its subsection path), the value and what is valid.
 */
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/base/types.h>

#include <set>
#include <string>
#include <vector>

namespace valsalva
{
  /// Splits @p s at @p delimiter and trims white space; empty pieces are dropped.
  std::vector<std::string> split_and_trim(const std::string &s, const char delimiter);

  /// The pieces joined with @p separator between them.
  std::string join(const std::vector<std::string> &pieces, const std::string &separator);

  /// Boundary ids as "0, 2, 3" for messages ("none" if there are none).
  std::string format_boundary_ids(const std::set<dealii::types::boundary_id> &ids);

  /// A comma-separated list of boundary ids, e.g. "0, 2, 3".
  std::vector<dealii::types::boundary_id>
  parse_boundary_ids(const std::string &entry, const std::string &value);

  /// Points separated by ';', coordinates by ',': "0.15, 0.2; 0.25, 0.2".
  template <int dim>
  std::vector<dealii::Point<dim>> parse_points(const std::string &entry,
                                               const std::string &value);

  /// Throws ExcMissingFile unless @p filename can be opened for reading.
  void check_readable_file(const std::string &entry, const std::string &filename);

  /// Throws ExcInvalidEntry unless value > 0 (or >= 0 if @p allow_zero).
  void check_positive(const std::string &entry, const double value, const bool allow_zero = false);

  /// The entry @p name of the current subsection, checked > 0 (or >= 0) in the user's units,
  /// so that an error shows the value as written; @p path is the subsection path for messages.
  double get_positive(dealii::ParameterHandler &prm, const std::string &name, const std::string &path,
                      const bool allow_zero = false);
} // namespace valsalva
