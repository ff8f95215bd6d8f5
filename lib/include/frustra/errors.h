// Errors the library throws for bad input; apps catch them and exit non-zero.
#pragma once

#include <stdexcept>
#include <string>

namespace frustra {

// A scene file that cannot be used. The message names the file and the element.
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An output that could not be written.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace frustra
