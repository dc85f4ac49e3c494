#include <valsalva/base/exceptions.h>
#include <valsalva/base/parameters.h>

#include <deal.II/base/utilities.h>

#include <fstream>
#include <sstream>

namespace valsalva
{
  std::vector<std::string> split_and_trim(const std::string &s, const char delimiter)
  {
    std::vector<std::string> pieces;
    for (const auto &piece : dealii::Utilities::split_string_list(s, delimiter))
      if (!piece.empty())
        pieces.push_back(piece);
    return pieces;
  }

  std::string join(const std::vector<std::string> &pieces, const std::string &separator)
  {
    std::string joined;
    for (std::size_t i = 0; i < pieces.size(); ++i)
      joined += (i ? separator : "") + pieces[i];
    return joined;
  }

  std::string format_boundary_ids(const std::set<dealii::types::boundary_id> &ids)
  {
    std::vector<std::string> names;
    for (const auto id : ids)
      names.push_back(std::to_string(id));
    return names.empty() ? std::string("none") : join(names, ", ");
  }

  std::vector<dealii::types::boundary_id>
  parse_boundary_ids(const std::string &entry, const std::string &value)
  {
    std::vector<dealii::types::boundary_id> ids;
    for (const auto &piece : split_and_trim(value, ','))
      {
        std::size_t used = 0;
        long        id   = -1;
        try
          {
            id = std::stol(piece, &used);
          }
        catch (...)
          {
            used = 0;
          }
        AssertThrow(used == piece.size() && id >= 0 && id < dealii::numbers::internal_face_boundary_id,
                    ExcInvalidEntry(entry,
                                    value,
                                    "expected a comma-separated list of boundary ids "
                                    "(whole numbers from 0 to 254)"));
        ids.push_back(static_cast<dealii::types::boundary_id>(id));
      }
    return ids;
  }

  template <int dim>
  std::vector<dealii::Point<dim>> parse_points(const std::string &entry, const std::string &value)
  {
    std::vector<dealii::Point<dim>> points;
    for (const auto &point_text : split_and_trim(value, ';'))
      {
        const auto coordinates = split_and_trim(point_text, ',');
        AssertThrow(coordinates.size() == dim,
                    ExcInvalidEntry(entry,
                                    value,
                                    "each point needs exactly " + std::to_string(dim) +
                                      " comma-separated coordinates; points are separated by ';'"));
        dealii::Point<dim> p;
        for (unsigned int d = 0; d < dim; ++d)
          {
            try
              {
                p[d] = std::stod(coordinates[d]);
              }
            catch (...)
              {
                AssertThrow(false,
                            ExcInvalidEntry(entry, value, "<" + coordinates[d] + "> is not a number"));
              }
          }
        points.push_back(p);
      }
    return points;
  }

  void check_readable_file(const std::string &entry, const std::string &filename)
  {
    std::ifstream in(filename);
    AssertThrow(!filename.empty() && in.good(), ExcMissingFile(entry, filename));
  }

  double get_positive(dealii::ParameterHandler &prm, const std::string &name, const std::string &path, const bool allow_zero)
  {
    const double value = prm.get_double(name);
    check_positive(path + "/" + name, value, allow_zero);
    return value;
  }

  void check_positive(const std::string &entry, const double value, const bool allow_zero)
  {
    std::ostringstream text;
    text << value;
    AssertThrow(value > 0 || (allow_zero && value == 0),
                ExcInvalidEntry(entry,
                                text.str(),
                                allow_zero ? "it must be zero or positive" : "it must be positive"));
  }

  template std::vector<dealii::Point<1>> parse_points<1>(const std::string &, const std::string &);
  template std::vector<dealii::Point<2>> parse_points<2>(const std::string &, const std::string &);
  template std::vector<dealii::Point<3>> parse_points<3>(const std::string &, const std::string &);
} // namespace valsalva
