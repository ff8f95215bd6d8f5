#include "frustra/kernel.h"

namespace frustra {
const char* to_string(Kernel kernel) {
  switch (kernel) {
    case Kernel::Double: return "double";
    case Kernel::Filtered: return "filtered";
    case Kernel::Exact: return "exact";
  }
  return "?";
}

std::optional<Kernel> parse_kernel(std::string_view name) {
  for (Kernel k : {Kernel::Double, Kernel::Filtered, Kernel::Exact})
    if (name == to_string(k)) return k;
  return std::nullopt;
}

// active_kernel and KernelScope live in predicates.cpp, beside the per-thread
// state the predicates read.

}  // namespace frustra
