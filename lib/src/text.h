// Numbers in messages: short and readable ("0.07", "2146", "1e-05"), not
// std::to_string's fixed six decimals.
#pragma once

#include <sstream>
#include <string>

namespace frustra {

inline std::string short_number(double x) {
  std::ostringstream os;
  os.precision(4);
  os << x;
  return os.str();
}

}  // namespace frustra
