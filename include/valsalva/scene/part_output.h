#pragma once
/**
 * The VTU fields of a part at one output step: displacement (and velocity in coupled runs),
 * J, von Mises stress (kPa), fibre stretch and frame, material id and subdomain, written as
 * <directory>/<part>_NNNN.pvtu and added to the part's .pvd record at @p time.
 */
#include <valsalva/io/output_files.h>
#include <valsalva/structure/elastic_forces.h>
#include <valsalva/structure/fibres.h>
#include <valsalva/structure/part.h>

#include <string>

namespace valsalva
{
  template <int dim>
  void write_part_fields(const structure::Part<dim> &part, const structure::FibreField<dim> &fibres,
                         const structure::CellQuantities &cells, const std::string &directory,
                         const unsigned int step, const double time, const bool with_velocity,
                         io::PvdRecord &record);
} // namespace valsalva
