// The two kinds of failure a command reports. InputError: the command refuses what it was given
// (a config key, a command-line value, a file's content); `cdas` exits 2 and names the file, key or
// field. Any other exception is a failure while running (a full disk, a rank that died); exit 1.
#pragma once

#include <stdexcept>

namespace cdas {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace cdas
