// What the shared library exports. It is built with hidden visibility: only
// what its public headers mark FRUSTRA_API is visible to a program linking it,
// and calls inside the library bind directly (meshoptimizer's MESHOPTIMIZER_API
// is the model). A static build of the same objects, for frustra's own tests
// and tools, sees everything.
#pragma once

#define FRUSTRA_API __attribute__((visibility("default")))
