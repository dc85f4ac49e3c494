#pragma once
/**
 * Errors a user can cause: each names the entry or file, the value, and what would be valid.
 * The program prints only the message (ExceptionBase::print_info), never a stack trace.
 */
#include <deal.II/base/exceptions.h>

#include <sstream>
#include <string>

namespace valsalva
{
  /// The message of @p e as the programs print it: print_info's text without leading blanks.
  inline std::string user_message(const dealii::ExceptionBase &e)
  {
    std::ostringstream message;
    e.print_info(message);
    std::string text = message.str();
    text.erase(0, text.find_first_not_of(" \n"));
    return text;
  }

  DeclException3(ExcInvalidEntry,
                 std::string,
                 std::string,
                 std::string,
                 << "The entry <" << arg1 << "> has the value <" << arg2
                 << ">, which is not valid: " << arg3);

  DeclException2(ExcMissingFile,
                 std::string,
                 std::string,
                 << "The file <" << arg2 << "> named by the entry <" << arg1
                 << "> does not exist or cannot be read.");

  DeclException1(ExcSceneError, std::string, << arg1);
} // namespace valsalva
