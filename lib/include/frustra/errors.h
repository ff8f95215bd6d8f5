// Errors the library throws for bad input; apps catch them and exit non-zero.
#pragma once

#include "frustra/export.h"

#include <stdexcept>
#include <string>

namespace frustra {

// A scene file that cannot be used. The message names the file and the element.
class FRUSTRA_API SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A file that could not be read or written (an image or a texture to read,
// an output to write). The message names the file.
class FRUSTRA_API IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace frustra
