#include <valsalva/base/exceptions.h>
#include <valsalva/image/model_builder.h>
#include <valsalva/scene/scene_model.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <filesystem>
#include <sstream>

namespace valsalva
{
  using namespace dealii;

  std::string scene_model_file(const std::string &scene_file)
  {
    ParameterHandler prm;
    prm.enter_subsection("Scene");
    prm.declare_entry("Model", "", Patterns::Anything());
    prm.leave_subsection();
    try
      {
        prm.parse_input(scene_file, "", /*skip_undefined=*/true);
      }
    catch (...)
      {
        return ""; // the scene's own reading reports what is wrong with the file
      }
    prm.enter_subsection("Scene");
    return prm.get("Model");
  }

  void build_scene_model_if_missing(const std::string &model_file, const MPI_Comm comm, std::ostream &log)
  {
    if (model_file.empty())
      return;
    const bool  root = Utilities::MPI::this_mpi_process(comm) == 0;
    std::string error;
    if (root)
      try
        {
          const auto parameters = image::ModelParameters::read(model_file);
          if (std::filesystem::exists(parameters.output_folder + "/summary.json"))
            log << "Model " << model_file << ": using the meshes in " << parameters.output_folder << "/" << std::endl;
          else
            {
              log << "Model " << model_file << ": building it first (no " << parameters.output_folder
                  << "/summary.json yet)" << std::endl;
              std::ostringstream quiet;
              image::build_model(parameters, quiet);
            }
        }
      catch (ExceptionBase &e)
        {
          error = "Scene/Model = " + model_file + ": " + user_message(e);
        }
      catch (std::exception &e)
        {
          error = "Scene/Model = " + model_file + ": " + e.what();
        }
    error = Utilities::MPI::broadcast(comm, error, 0);
    AssertThrow(error.empty(), ExcMessage(error));
  }
} // namespace valsalva
