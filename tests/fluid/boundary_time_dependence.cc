// A time step makes the fluid's constraints anew only when a prescribed velocity depends on
// the time t (BoundaryConditions::dirichlet_data_depend_on_time). Property tested: the answer
// for velocity expressions that use t (alone, in products, inside functions) and for ones that
// do not but contain the letter t inside other names (sqrt, atan2, exp of a constant named pi);
// a time-dependent traction pressure never counts (it does not enter the constraints), nor does
// a no-slip boundary. Expected values: from reading the expressions.
#include <valsalva/fluid/boundary_conditions.h>

#include "../tests.h"

using valsalva::testing::out;

namespace
{
  bool depends_on_time(const std::string &velocity, const std::string &type = "velocity")
  {
    dealii::ParameterHandler prm;
    valsalva::fluid::BoundaryConditions<2>::declare_parameters(prm, {0, 1});
    prm.parse_input_from_string("subsection Boundary conditions\n  set Boundary ids = 0, 1\n"
                                "  subsection Boundary 0\n    set Type = " + type + "\n    set Velocity = " + velocity +
                                "\n  end\n  subsection Boundary 1\n    set Type = traction\n"
                                "    set Pressure = 1000*sin(2*pi*t)\n  end\nend\n");
    valsalva::fluid::BoundaryConditions<2> conditions;
    conditions.parse_parameters(prm);
    return conditions.dirichlet_data_depend_on_time();
  }
} // namespace

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  for (const std::string velocity : {"4*y*(1-y)*t; 0", "0; sin(2*pi*t)", "t; 0", "exp(-t/0.1)*x; y", "0.5*(1-cos(pi*t)); 0"})
    out() << "'" << velocity << "' depends on t: " << valsalva::testing::yes_no(depends_on_time(velocity)) << std::endl;
  for (const std::string velocity : {"sqrt(x); 0", "atan2(y, x); exp(pi)", "4*y*(1-y); 0", "0; 0"})
    out() << "'" << velocity << "' does not depend on t: " << valsalva::testing::yes_no(!depends_on_time(velocity))
          << std::endl;
  out() << "a no-slip boundary (its Velocity entry unused) does not: "
        << valsalva::testing::yes_no(!depends_on_time("t; 0", "no-slip")) << std::endl;
}
