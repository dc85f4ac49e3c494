#include <valsalva/base/exceptions.h>
#include <valsalva/image/model_builder.h>

#include <deal.II/base/exceptions.h>

#include <iomanip>
#include <iostream>
#include <sstream>

namespace valsalva::image
{
  int run_model_command_line(const std::vector<std::string> &arguments, std::ostream &out, std::ostream &err)
  {
    const char *usage = "Usage:\n"
                        "  valsalva-model MODEL.prm                 build the model (meshes, pictures, summary)\n"
                        "  valsalva-model --print-parameters        print the documented model parameters\n";
    try
      {
        if (arguments.size() == 1 && arguments[0] == "--print-parameters")
          {
            dealii::ParameterHandler prm;
            ModelParameters::declare_parameters(prm);
            prm.print_parameters(out, dealii::ParameterHandler::PRM);
            return 0;
          }
        if (arguments.size() != 1 || arguments[0].empty() || arguments[0][0] == '-')
          {
            err << usage;
            return 1;
          }
        const ModelParameters parameters = ModelParameters::read(arguments[0]);
        out << "Model " << arguments[0] << " -> " << parameters.output_folder << "/" << std::endl;
        const ModelReport r = build_model(parameters, out);
        out << std::setprecision(3) << "Annulus " << r.root.annulus_diameter << " cm, sinuses " << r.root.sinus_diameter << " cm, STJ "
            << r.root.stj_diameter << " cm; wall " << r.wall_cells << " hexahedra (min scaled Jacobian "
            << r.wall_quality.min_scaled_jacobian << "); leaflets 3 x " << r.leaflet_cells
            << " tetrahedra, " << (parameters.leaflets.free_edge_opening > 0 ? "open area as meshed (partly open) " : "closed open area ")
            << 100 * r.closure.open_area_fraction << " %\n"
            << "Summary: " << parameters.output_folder << "/summary.md" << std::endl;
        return 0;
      }
    catch (dealii::ExceptionBase &e)
      {
        err << "valsalva-model: error: " << user_message(e) << std::endl;
        return 1;
      }
    catch (std::exception &e)
      {
        err << "valsalva-model: error: " << e.what() << std::endl;
        return 1;
      }
  }
} // namespace valsalva::image
