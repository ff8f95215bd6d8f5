#include "frustra/kernel.h"

namespace frustra {
namespace {

thread_local Kernel current = Kernel::Filtered;

}  // namespace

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

Kernel active_kernel() { return current; }

KernelScope::KernelScope(Kernel kernel) : previous_(current) { current = kernel; }
KernelScope::~KernelScope() { current = previous_; }

}  // namespace frustra
