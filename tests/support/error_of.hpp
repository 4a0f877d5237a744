// Test helper: the message of the exception (an InputError unless told) that a call throws.
#pragma once

#include <string>

#include "job/input_error.hpp"

namespace pw_test {

// The what() of the E that `f` throws, or "" when it does not throw (other exceptions pass).
template <class E = pw::InputError, class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "";
}

}  // namespace pw_test
