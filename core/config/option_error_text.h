#pragma once
// The text of a Boost.Program_options error, made without calling what() on errors that carry
// an option name.
//
// Boost 1.74's error_with_option_name::what() replaces each placeholder ("%value%",
// "%original_token%", ...) until none is left, so an input token that contains its own
// placeholder (an INI section "[%original_token%]", a value "%value%") makes what() loop
// forever: one crafted config or robot file hangs the process that reads it (found by
// fuzz.config_ini and fuzz.robot_ini). This fills the template in one pass instead, and shows
// control characters of the hostile token as \xNN so the message is safe to print.

#include <boost/program_options/errors.hpp>
#include <string>

namespace evoloco {

std::string option_error_text(const boost::program_options::error& e);

}  // namespace evoloco
