// The valsalva program: runs, checks or documents a scene. All logic is in the library
// (valsalva::run_command_line) so that tests can call it with their own arguments.
#include <valsalva/scene/command_line.h>

int main(int argc, char **argv)
{
  return valsalva::run_command_line(argc, argv);
}
