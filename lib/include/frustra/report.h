// The light pass's report as JSON, for scripts and for --ledger-json: the
// ledger (see Ledger::to_json: "total" and "lights" at the top level) and what
// the pass did:
//   "kernel": "double" | "filtered" | "exact",
//   "predicates": {"calls", "filter_failures", "exact_zeros"},
//   "beams": {"split", "quartered", "reflected", "refracted", "culled",
//             "truncated", "over_budget", "inside_out", "converging",
//             "past_focus", "landed_unsplit", "fragments", "max_generation",
//             "max_partition_correction", "seconds"}
// ("over_budget": of the truncated, those the beam budget left untraced).
// filter_failures counts the predicate calls the floating-point filter could
// not certify: they went on to exact arithmetic, and mark where the scene's
// degeneracies are.
#pragma once

#include "frustra/export.h"

#include "frustra/tracer.h"

#include <string>

namespace frustra {

FRUSTRA_API std::string report_json(const LightTransport& transport, const TraceOptions& options);

}  // namespace frustra
