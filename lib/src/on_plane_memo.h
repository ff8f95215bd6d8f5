// The points a split has constructed on planes, for the predicates (see
// OnPlaneScope, predicate_state.h): a hash set of (plane, point), the plane in a
// canonical form so that its flip, a neighbour's copy, finds it too. Open
// addressing with linear probing; emptied in constant time by a generation
// count, since one is reused for every split a thread does.
#pragma once

#include "frustra/apex.h"
#include "frustra/math.h"

#include <bit>
#include <cstdint>
#include <vector>

namespace frustra {

class OnPlaneMemo {
 public:
  void clear() {
    count_ = 0;
    if (++generation_ == 0) {  // wrapped: stamps from 2^32 splits ago would look fresh
      for (Slot& s : slots_) s.generation = 0;
      generation_ = 1;
    }
  }
  // Frees the table if an unusually large split grew it beyond kKeptSlots:
  // that is one split's working memory, and a thread keeps only a table the
  // size of an ordinary split's for the next.
  void trim() {
    if (slots_.size() > kKeptSlots) {
      std::vector<Slot>().swap(slots_);
      count_ = 0;
      generation_ = 1;
    }
  }
  std::size_t bytes() const { return slots_.capacity() * sizeof(Slot); }
  void insert(const Apex& a, const Vec3& b, const Vec3& c, const Vec3& x) {
    if (2 * (count_ + 1) > slots_.size()) grow();  // at most half full
    const Key key = make_key(a, b, c, x);
    for (std::size_t i = hash(key) & (slots_.size() - 1);; i = (i + 1) & (slots_.size() - 1)) {
      if (slots_[i].generation != generation_) {
        slots_[i] = {key, generation_};
        ++count_;
        return;
      }
      if (slots_[i].key == key) return;
    }
  }
  bool contains(const Apex& a, const Vec3& b, const Vec3& c, const Vec3& x) const {
    if (count_ == 0) return false;
    const Key key = make_key(a, b, c, x);
    for (std::size_t i = hash(key) & (slots_.size() - 1);; i = (i + 1) & (slots_.size() - 1)) {
      const Slot& s = slots_[i];
      if (s.generation != generation_) return false;
      if (s.key == key) return true;
    }
  }

 private:
  struct Key {
    Vec3 a, b, c, x;  // b before c (lex_less)
    bool at_infinity;
    bool operator==(const Key&) const = default;
  };
  struct Slot {
    Key key;
    std::uint32_t generation = 0;
  };
  static constexpr std::size_t kKeptSlots = std::size_t(1) << 14;  // 1.8 MB
  static Key make_key(const Apex& a, const Vec3& b, const Vec3& c, const Vec3& x) {
    return lex_less(c, b) ? Key{a.p, c, b, x, a.at_infinity} : Key{a.p, b, c, x, a.at_infinity};
  }
  static std::size_t hash(const Key& k) {
    std::uint64_t h = k.at_infinity ? 0x9e3779b97f4a7c15ull : 0;
    for (const Vec3* v : {&k.a, &k.b, &k.c, &k.x})
      for (int i = 0; i < 3; ++i) h = (h ^ std::bit_cast<std::uint64_t>((*v)[i])) * 0x100000001b3ull;
    return std::size_t(h ^ (h >> 29));
  }
  void grow() {
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(old.empty() ? 256 : 2 * old.size(), Slot{});
    const std::uint32_t live = generation_;
    generation_ = 1;
    count_ = 0;
    for (const Slot& s : old)
      if (s.generation == live) reinsert(s.key);
  }
  void reinsert(const Key& key) {  // one known to be absent
    for (std::size_t i = hash(key) & (slots_.size() - 1);; i = (i + 1) & (slots_.size() - 1))
      if (slots_[i].generation != generation_) {
        slots_[i] = {key, generation_};
        ++count_;
        return;
      }
  }

  std::vector<Slot> slots_;
  std::uint32_t generation_ = 1;
  std::size_t count_ = 0;
};

}  // namespace frustra
