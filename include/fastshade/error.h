#pragma once

#include <stdexcept>
#include <string>

namespace fastshade {

// Every failure of the library is an Error whose message is one line that names the
// file (where there is one) and the problem, e.g. "bunny.obj: index 9 out of range".
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace fastshade
