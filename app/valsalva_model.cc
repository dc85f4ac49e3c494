// The valsalva-model program: builds the wall and leaflet meshes of a model from a CT image.
// All logic is in the library (valsalva::image::run_model_command_line), so tests can call it.
#include <valsalva/image/model_builder.h>

#include <deal.II/base/mpi.h>

#include <iostream>

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  return valsalva::image::run_model_command_line(std::vector<std::string>(argv + 1, argv + argc), std::cout, std::cerr);
}
