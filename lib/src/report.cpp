#include "frustra/report.h"

#include <nlohmann/json.hpp>

namespace frustra {

std::string report_json(const LightTransport& transport, const TraceOptions& options) {
  nlohmann::json j = nlohmann::json::parse(transport.ledger.to_json());
  const TraceStats& s = transport.stats;
  j["kernel"] = to_string(options.kernel);
  j["predicates"] = {{"calls", s.predicate_calls},
                     {"filter_failures", s.filter_failures},
                     {"exact_zeros", s.predicate_zeros}};
  j["beams"] = {{"split", s.beams},
                {"quartered", s.subdivided},
                {"reflected", s.reflected},
                {"refracted", s.refracted},
                {"culled", s.culled},
                {"truncated", s.truncated},
                {"over_budget", s.over_budget},
                {"inside_out", s.inside_out},
                {"converging", s.converging},
                {"past_focus", s.past_focus},
                {"landed_unsplit", s.landed_unsplit},
                {"fragments", s.fragments},
                {"max_generation", s.max_generation},
                {"max_partition_correction", s.max_partition_error},
                {"seconds", s.seconds}};
  return j.dump(2);
}

}  // namespace frustra
