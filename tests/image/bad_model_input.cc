// Bad entries of a model file (valsalva-model's .prm) stop ModelParameters::read with a
// message that names the entry and the value and says what would be valid. Each case is the
// shipped prm/model/aortic_root_ct.prm with one entry overridden. Expected, for each case: an
// exception whose message contains the listed names (the entries' own documentation,
// valsalva-model --print-parameters, states the valid ranges).
#include "../tests.h"

#include <valsalva/image/model_builder.h>

#include <deal.II/base/exceptions.h>

#include <filesystem>
#include <fstream>
#include <vector>

using namespace valsalva::testing;

namespace
{
  // The shipped model file's entries name data/ relative to the repository, where the test reads it.
  const std::string here = std::filesystem::current_path().string();

  void expect_rejected(const std::string &what, const std::string &override, const std::vector<std::string> &names)
  {
    {
      std::ofstream file(here + "/model.prm");
      file << read_file(std::string(VALSALVA_SOURCE_DIR) + "/prm/model/aortic_root_ct.prm") << override;
    }
    std::string message;
    try
      {
        valsalva::image::ModelParameters::read(here + "/model.prm");
      }
    catch (const std::exception &e)
      {
        message = e.what();
      }
    bool all = !message.empty();
    for (const auto &name : names)
      all = all && message.find(name) != std::string::npos;
    out() << what << ": rejected, message names";
    for (const auto &name : names)
      out() << " <" << name << ">";
    out() << ": " << yes_no(all) << std::endl;
    if (!all)
      std::cerr << what << ": " << message << std::endl;
  }
} // namespace

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  dealii::deal_II_exceptions::disable_abort_on_exception();
  out() << "prm/model/aortic_root_ct.prm with one entry changed" << std::endl; // opens ./output before the cd
  std::filesystem::current_path(VALSALVA_SOURCE_DIR);
  expect_rejected("radius modes the rays cannot resolve",
                  "subsection Wall\n  set Cells around = 8\nend\nsubsection Leaflets\n  set Radius modes = 4\nend\n",
                  {"Leaflets/Radius modes", "4", "Wall/Cells around (8)", "up to 3"});
  expect_rejected("commissure grading above 1", "subsection Leaflets\n  set Commissure grading = 1.5\nend\n",
                  {"Commissure grading", "1.5"});
  expect_rejected("odd cells across", "subsection Leaflets\n  set Cells = 13, 8, 2\nend\n",
                  {"Leaflets/Cells", "13, 8, 2", "even"});
  expect_rejected("free edge opening above 0.8", "subsection Leaflets\n  set Free edge opening = 0.9\nend\n",
                  {"Free edge opening", "0.9"});
}
