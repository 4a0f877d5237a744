// pipewalker/job/input_error.hpp — bad input: a job file, a --set, a command-line value, a file
// given to read. The message already names the file and line or the key, and what was expected;
// the executable turns it into exit code 2, the Python module into ValueError.
#pragma once

#include <stdexcept>

namespace pw {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace pw
