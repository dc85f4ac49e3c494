#include <valsalva/base/exceptions.h>
#include <valsalva/base/parameters.h>
#include <valsalva/scene/command_line.h>
#include <valsalva/scene/fluid_simulation.h>
#include <valsalva/scene/scene.h>
#include <valsalva/scene/scene_model.h>
#include <valsalva/scene/structure_simulation.h>

#include <deal.II/base/mpi.h>

#include <iostream>
#include <sstream>

namespace valsalva
{
  using namespace dealii;

  namespace
  {
    const char *usage = "Usage:\n"
                        "  valsalva SCENE.prm                    run a scene (also: mpirun -np N valsalva SCENE.prm)\n"
                        "  valsalva --print-parameters [SCENE]   print the complete documented parameter file\n"
                        "  valsalva --dry-run SCENE.prm          check a scene and report what it would build\n"
                        "  valsalva --restart DIR SCENE.prm      continue a run from a checkpoint: DIR is a checkpoint\n"
                        "                                        folder or an output folder (its newest checkpoint)\n";

    template <int dim>
    int run_scene(Scene &scene, const bool dry_run, const std::string &restart, std::ostream &out, const MPI_Comm comm)
    {
      ConditionalOStream log(out, Utilities::MPI::this_mpi_process(comm) == 0);
      const auto        &p = scene.parameters();
      log << "Scene " << scene.filename() << " (" << dim << "d)" << std::endl;
      std::vector<std::string> on, off;
      for (const auto &e : known_effects())
        (p.has(e) ? on : off).push_back(e);
      log << "Effects on: " << join(on, ", ") << "; off (not built): " << (off.empty() ? "none" : join(off, ", "))
          << std::endl;
      if (!p.has("fluid"))
        {
          auto &prm = scene.prm();
          prm.enter_subsection("Checkpoints");
          const std::string restart_entry = prm.get("Restart from");
          prm.leave_subsection();
          AssertThrow(restart.empty() && restart_entry.empty(),
                      ExcInvalidEntry("Checkpoints/Restart from (or --restart)", restart.empty() ? restart_entry : restart,
                                      "a structure-only scene is quasi-static: it has no time steps to continue"));
          StructureSimulation<dim> simulation(scene, comm, out);
          if (dry_run)
            {
              log << "Dry run: the scene is valid.\n";
              for (const auto &line : simulation.report())
                log << "  " << line << '\n';
              log << "  output: " << p.output_directory << "/" << std::endl;
              return 0;
            }
          simulation.run();
          return 0;
        }
      FluidSimulation<dim> simulation(scene, comm, out);
      if (dry_run)
        {
          const auto r = simulation.report();
          log << "Dry run: the scene is valid.\n"
              << "  fluid mesh: " << r.n_cells << " active cells\n"
              << "  fluid DoFs: " << r.n_velocity_dofs + r.n_pressure_dofs << " (" << r.n_velocity_dofs
              << " velocity + " << r.n_pressure_dofs << " pressure)\n"
              << "  time: "
              << (p.steady ? std::string("steady solve") :
                             std::to_string(p.start_time) + " s to " + std::to_string(p.end_time) + " s, dt " +
                               std::to_string(p.time_step) + " s")
              << "\n";
          for (const auto &line : r.coupled_parts)
            log << "  " << line << "\n";
          log << "  output: " << p.output_directory << "/" << std::endl;
          return 0;
        }
      simulation.run(restart);
      return 0;
    }
  } // namespace

  int run_arguments(const std::vector<std::string> &arguments, std::ostream &out, std::ostream &err)
  {
    return run_arguments(arguments, out, err, MPI_COMM_WORLD);
  }

  int run_arguments(const std::vector<std::string> &arguments, std::ostream &out, std::ostream &err, MPI_Comm comm)
  {
    const bool root = Utilities::MPI::this_mpi_process(comm) == 0;
    try
      {
        if (arguments.empty() || arguments[0] == "--help" || arguments[0] == "-h")
          {
            (root ? (arguments.empty() ? err : out) : out) << (root ? usage : "");
            return arguments.empty() ? 1 : 0;
          }
        if (arguments[0] == "--print-parameters")
          {
            AssertThrow(arguments.size() <= 2, ExcSceneError(std::string("--print-parameters takes at most one scene.\n") + usage));
            if (arguments.size() == 2) // the scene's mesh entries name the model's files
              build_scene_model_if_missing(scene_model_file(arguments[1]), comm, err);
            const Scene scene = arguments.size() == 2 ? Scene(arguments[1]) : Scene();
            if (root)
              scene.print_parameters(out);
            return 0;
          }
        const bool dry_run = arguments[0] == "--dry-run";
        const bool restart = arguments[0] == "--restart";
        AssertThrow(arguments.size() == (dry_run ? 2u : restart ? 3u : 1u) && arguments.back()[0] != '-',
                    ExcSceneError("Unexpected arguments.\n" + std::string(usage)));
        const std::string restart_directory = restart ? arguments[1] : "";
        // The model's meshes must exist before the scene's entries are checked (they name them).
        build_scene_model_if_missing(scene_model_file(arguments.back()), comm, out);
        Scene scene(arguments.back());
        return scene.parameters().dimension == 2 ? run_scene<2>(scene, dry_run, restart_directory, out, comm) :
                                                   run_scene<3>(scene, dry_run, restart_directory, out, comm);
      }
    catch (ExceptionBase &e)
      {
        if (root)
          err << "valsalva: error: " << user_message(e) << std::endl;
        return 1;
      }
    catch (std::exception &e)
      {
        if (root)
          err << "valsalva: error: " << e.what() << std::endl;
        return 1;
      }
  }

  int run_command_line(int argc, char **argv)
  {
    Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
    return run_arguments(std::vector<std::string>(argv + 1, argv + argc), std::cout, std::cerr);
  }
} // namespace valsalva
