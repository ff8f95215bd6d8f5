#include "frustra/ledger.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>

namespace frustra {

double LedgerEntry::rel_imbalance() const {
  const double e = sum(emitted);
  if (e == 0.0) return 0.0;
  return std::abs(e + sum(shading_gain) - sum(accounted())) / e;
}

LedgerEntry& LedgerEntry::operator+=(const LedgerEntry& o) {
  emitted += o.emitted;
  deposited += o.deposited;
  escaped += o.escaped;
  absorbed += o.absorbed;
  scattered += o.scattered;
  culled += o.culled;
  truncated += o.truncated;
  shading_gain += o.shading_gain;
  return *this;
}

LedgerEntry Ledger::total() const {
  LedgerEntry t;
  t.light = "total";
  for (const LedgerEntry& e : lights) t += e;
  return t;
}

void Ledger::print(std::ostream& os) const {
  auto row = [&](const LedgerEntry& e) {
    os << "  " << std::left << std::setw(16) << e.light.substr(0, 16) << std::right
       << std::scientific << std::setprecision(6) << std::setw(14) << sum(e.emitted)
       << std::setw(14) << sum(e.deposited) << std::setw(14) << sum(e.escaped) << std::setw(14)
       << sum(e.absorbed) << std::setw(14) << sum(e.scattered) << std::setw(14) << sum(e.culled) << std::setw(14) << sum(e.truncated)
       << std::setw(14) << sum(e.shading_gain) << std::setw(11) << std::setprecision(2) << e.rel_imbalance() << "\n";
  };
  os << "light ledger (W, summed over bands)\n"
     << "  " << std::left << std::setw(16) << "light" << std::right << std::setw(14) << "emitted"
     << std::setw(14) << "deposited" << std::setw(14) << "escaped" << std::setw(14) << "absorbed"
     << std::setw(14) << "scattered"     << std::setw(14) << "culled" << std::setw(14) << "truncated" << std::setw(14) << "shading gain" << std::setw(11) << "imbalance"
     << "\n";
  for (const LedgerEntry& e : lights) row(e);
  if (lights.size() > 1) row(total());
  os << std::defaultfloat;
}

namespace {

nlohmann::json spectrum_json(const Spectrum& s) {
  return {{"r", s.x}, {"g", s.y}, {"b", s.z}, {"sum", sum(s)}};
}

nlohmann::json entry_json(const LedgerEntry& e) {
  return {{"light", e.light},
          {"emitted", spectrum_json(e.emitted)},
          {"deposited", spectrum_json(e.deposited)},
          {"escaped", spectrum_json(e.escaped)},
          {"absorbed", spectrum_json(e.absorbed)},
          {"scattered", spectrum_json(e.scattered)},
          {"culled", spectrum_json(e.culled)},
          {"truncated", spectrum_json(e.truncated)},
          {"shading_gain", spectrum_json(e.shading_gain)},
          {"rel_imbalance", e.rel_imbalance()}};
}

}  // namespace

std::string Ledger::to_json() const {
  nlohmann::json j;
  j["total"] = entry_json(total());
  j["lights"] = nlohmann::json::array();
  for (const LedgerEntry& e : lights) j["lights"].push_back(entry_json(e));
  return j.dump(2);
}

}  // namespace frustra
