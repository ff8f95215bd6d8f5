// The light pass's output storage: footprints written into arenas and read
// back through views (footprints.h), and the on-plane memo's release of what
// a large split grew (on_plane_memo.h).
#include "frustra/footprints.h"
#include "frustra/scene.h"
#include "footprint_arena.h"
#include "on_plane_memo.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace frustra {
namespace {

// What a footprint was written from, to compare with what is read back.
struct Written {
  Footprint record;
  std::string beam;
  ConvexPolygon section, source;
  std::optional<PointPlane> medium;
  std::vector<ConvexPolygon> pieces;
};

Written random_footprint(std::mt19937_64& rng, std::size_t pieces) {
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  auto point = [&] { return Vec3(u(rng), u(rng), u(rng)); };
  Written w;
  w.record.triangle = int(rng() % 1000);
  w.record.light = int(rng() % 3);
  w.record.front = rng() % 2 == 0;
  w.record.apex = rng() % 2 ? Apex(point()) : Apex::infinite(glm::normalize(point()));
  w.record.intensity = Spectrum(u(rng), u(rng), u(rng));
  if (rng() % 2) w.record.axis = point();
  w.record.density = u(rng);
  w.record.extinction = Spectrum(u(rng));
  // Ids from empty to longer than a short string's inline buffer.
  for (std::size_t k = rng() % 40; k > 0; --k) w.beam += char('0' + rng() % 10);
  for (std::size_t k = 3 + rng() % 4; k > 0; --k) w.section.v.push_back(point());
  if (rng() % 2)
    for (std::size_t k = w.section.v.size(); k > 0; --k) w.source.v.push_back(point());
  if (rng() % 2) w.medium = PointPlane{Apex(point()), point(), point()};
  for (std::size_t p = 0; p < pieces; ++p) {
    ConvexPolygon poly;
    for (std::size_t k = 3 + rng() % 6; k > 0; --k) poly.v.push_back(point());
    w.pieces.push_back(std::move(poly));
  }
  return w;
}

void expect_same(const Written& w, const Footprint& f) {
  EXPECT_EQ(f.triangle, w.record.triangle);
  EXPECT_EQ(f.light, w.record.light);
  EXPECT_EQ(f.front, w.record.front);
  EXPECT_EQ(f.apex, w.record.apex);
  EXPECT_EQ(f.intensity, w.record.intensity);
  EXPECT_EQ(f.axis, w.record.axis);
  EXPECT_EQ(f.density, w.record.density);
  EXPECT_EQ(f.extinction, w.record.extinction);
  EXPECT_EQ(f.beam, w.beam);
  ASSERT_EQ(f.medium_entry != nullptr, w.medium.has_value());
  if (w.medium) {
    EXPECT_EQ(f.medium_entry->a, w.medium->a);
    EXPECT_EQ(f.medium_entry->b, w.medium->b);
    EXPECT_EQ(f.medium_entry->c, w.medium->c);
  }
  EXPECT_TRUE(std::equal(f.beam_section.v.begin(), f.beam_section.v.end(), w.section.v.begin(), w.section.v.end()));
  EXPECT_TRUE(std::equal(f.source.v.begin(), f.source.v.end(), w.source.v.begin(), w.source.v.end()));
  ASSERT_EQ(f.pieces.size(), w.pieces.size());
  std::size_t k = 0;
  for (const PolygonView p : f.pieces) {
    EXPECT_TRUE(std::equal(p.v.begin(), p.v.end(), w.pieces[k].v.begin(), w.pieces[k].v.end())) << "piece " << k;
    ++k;
  }
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(&f) % alignof(Footprint), 0u);
}

// Thousands of footprints of every shape, one with so many pieces that it
// takes a block of its own: each reads back exactly what was written, after
// all the others (nothing moves once stored), in lists and their copies.
TEST(Footprints, ArenaKeepsEveryFootprintAsWritten) {
  std::mt19937_64 rng(7);
  std::vector<Written> written;
  std::vector<const Footprint*> stored;
  std::vector<FootprintArena> arenas(2);
  for (int i = 0; i < 6000; ++i) {
    // Footprint 2500: 40,000 pieces (several MB), bigger than any block.
    written.push_back(random_footprint(rng, i == 2500 ? 40000 : rng() % 12));
    const Written& w = written.back();
    FootprintArena& a = arenas[i % 2];
    stored.push_back(&a.add(w.record, w.beam, w.section, w.source, w.medium ? &*w.medium : nullptr, w.pieces));
  }
  std::size_t used = 0, reserved = 0;
  for (const FootprintArena& a : arenas) {
    EXPECT_LE(a.used_bytes(), a.reserved_bytes());
    used += a.used_bytes();
    reserved += a.reserved_bytes();
  }
  // The blocks are filled: what is left unused is at most the open block of
  // each arena and the tails of the others.
  EXPECT_LE(reserved, used + used / 50 + 2 * (std::size_t(4) << 20));

  // Arenas move with their blocks, the footprints staying where they are;
  // one moved from is empty, and what it stores next goes to a block of its own.
  FootprintArena moved = std::move(arenas[1]);
  EXPECT_EQ(arenas[1].reserved_bytes(), 0u);
  written.push_back(random_footprint(rng, 3));
  const Written& w = written.back();
  stored.push_back(&arenas[1].add(w.record, w.beam, w.section, w.source, w.medium ? &*w.medium : nullptr, w.pieces));
  EXPECT_GT(arenas[1].reserved_bytes(), 0u);
  arenas.push_back(std::move(moved));

  const FootprintList list = footprint_list(stored, std::move(arenas));
  const FootprintList copy = list;
  ASSERT_EQ(list.size(), written.size());
  EXPECT_GE(list.bytes(), used);
  std::size_t i = 0;
  for (const Footprint& f : list) {
    ASSERT_EQ(&f, &copy[i]);  // a copy shares the storage
    expect_same(written[i], f);
    if (HasFailure()) FAIL() << "footprint " << i;
    ++i;
  }
}

// A footprint bigger than the block next in line (64 KiB first) but not big
// enough for a block of its own (over 1 MiB) once overflowed its block: the
// StainedGlassLamp's floor, one triangle cut into thousands of pieces, was the
// first footprint of its arena. Every size around the block sizes, first in a
// fresh arena and after a few small ones, fits in what the arena reserved and
// reads back as written (ASan sees any overflow in the sanitizer build).
TEST(Footprints, ArenaHoldsAFootprintBiggerThanItsNextBlock) {
  std::mt19937_64 rng(11);
  // Pieces of 3-8 vertices, 24 B each, plus 4 B: about 150 B a piece.
  for (const std::size_t pieces : {300, 450, 900, 1800, 3500, 6900, 7100, 14000, 30000}) {
    for (const int small_first : {0, 3}) {
      FootprintArena arena;
      std::vector<Written> written;
      std::vector<const Footprint*> stored;
      for (int i = 0; i <= small_first; ++i) {
        written.push_back(random_footprint(rng, i == small_first ? pieces : 2));
        const Written& w = written.back();
        stored.push_back(&arena.add(w.record, w.beam, w.section, w.source, w.medium ? &*w.medium : nullptr, w.pieces));
        ASSERT_LE(arena.used_bytes(), arena.reserved_bytes()) << pieces << " pieces after " << i << " small";
      }
      for (std::size_t i = 0; i < written.size(); ++i) {
        expect_same(written[i], *stored[i]);
        if (HasFailure()) FAIL() << pieces << " pieces, footprint " << i;
      }
    }
  }
}

// The memo freed after a large split still answers correctly: nothing of the
// old split is found, and new points are.
// The irradiance of a footprint shown through its source (a curved beam's,
// Footprint::source) integrated over triangle abc of its landing (midpoint
// rule on 4^7 triangles).
double integral_over(const Scene& scene, const Footprint& f, const Vec3& normal, const Vec3& a0, const Vec3& b0,
                     const Vec3& c0) {
  double sum = 0.0;
  std::function<void(const Vec3&, const Vec3&, const Vec3&, int)> go = [&](const Vec3& a, const Vec3& b, const Vec3& c,
                                                                           int depth) {
    if (depth == 7) {
      sum += 0.5 * glm::length(glm::cross(b - a, c - a)) * footprint_irradiance(scene, f, (a + b + c) / 3.0, normal).x;
      return;
    }
    const Vec3 ab = 0.5 * (a + b), bc = 0.5 * (b + c), ca = 0.5 * (c + a);
    go(a, ab, ca, depth + 1), go(ab, b, bc, depth + 1), go(ca, bc, c, depth + 1), go(ab, bc, ca, depth + 1);
  };
  go(a0, b0, c0, 0);
  return sum;
}

// A footprint shown through its source triangle carries the beam's flux
// through that triangle of its section, wherever the true rays land it: I
// times the solid angle the apex sees it under, or its area across parallel
// rays. Turned over (stored reversed, as the true rays' landing is when they
// crossed a focus) it carries the same. Two fan triangles of one section
// whose landings overlap (the true rays folded it over) each carry their own.
TEST(Footprints, ShownThroughTheSourceTheyCarryItsFlux) {
  const Scene scene;
  // A quadrilateral section at z = 1 landing at z = -0.5 by two different
  // affine maps on its fan triangles (0, 1, 2) and (0, 2, 3); the folded
  // landing puts corner 3 where the second triangle covers part of the first.
  const std::vector<Vec3> source{{0.1, 0.1, 1.0}, {0.4, 0.0, 1.0}, {0.5, 0.3, 1.0}, {0.15, 0.45, 1.0}};
  const std::vector<Vec3> landing{{0.3, 0.2, -0.5}, {1.1, 0.1, -0.5}, {1.0, 0.9, -0.5}, {0.2, 1.3, -0.5}};
  const std::vector<Vec3> folded{{0.3, 0.2, -0.5}, {1.1, 0.1, -0.5}, {1.0, 0.9, -0.5}, {1.3, 0.3, -0.5}};
  const Vec3 normal(0.0, 0.0, 1.0);
  for (const auto* land : {&landing, &folded})
    for (const bool parallel : {false, true})
      for (const bool reversed : {false, true})
        for (std::size_t j = 1; j + 1 < source.size(); ++j) {
          Footprint f;
          f.apex = parallel ? Apex::infinite(glm::normalize(Vec3(0.1, 0.2, -1.0))) : Apex(Vec3(0.2, -0.1, 1.8));
          f.intensity = Spectrum(3.0);
          f.density = 0.75;
          std::vector<Vec3> s{source[0], source[j], source[j + 1]}, l{(*land)[0], (*land)[j], (*land)[j + 1]};
          if (reversed) std::reverse(s.begin(), s.end()), std::reverse(l.begin(), l.end());
          f.source = {s};
          f.beam_section = {l};
          const double expected = 3.0 * 0.75 * beam_measure(ConvexPolygon{{source[0], source[j], source[j + 1]}}, f.apex);
          EXPECT_NEAR(integral_over(scene, f, normal, l[0], l[1], l[2]), expected, 1e-5 * expected)
              << (land == &folded ? "folded, " : "") << (parallel ? "parallel" : "from a point")
              << (reversed ? ", turned over" : "") << ", fan triangle " << j;
        }
}

TEST(Footprints, OnPlaneMemoTrimmedAfterALargeSplitStartsEmpty) {
  OnPlaneMemo memo;
  const Apex a(Vec3(0.0));
  const Vec3 b(1, 0, 0), c(0, 1, 0);
  for (int round = 0; round < 3; ++round) {
    memo.clear();
    const int n = round == 1 ? 100000 : 50;  // the middle one grows the table past what is kept
    for (int i = 0; i < n; ++i) memo.insert(a, b, c, Vec3(i, round, 0));
    for (int i = 0; i < n; ++i) ASSERT_TRUE(memo.contains(a, c, b, Vec3(i, round, 0))) << round << " " << i;
    ASSERT_FALSE(memo.contains(a, b, c, Vec3(n, round, 0)));
    const std::size_t grown = memo.bytes();
    memo.trim();
    if (round == 1) {
      EXPECT_GT(grown, std::size_t(8) << 20);
      EXPECT_EQ(memo.bytes(), 0u);
    } else {
      EXPECT_EQ(memo.bytes(), grown);  // an ordinary split's table is kept for the next
    }
    memo.clear();
    for (int i = 0; i < n; i += 97) ASSERT_FALSE(memo.contains(a, b, c, Vec3(i, round, 0))) << round << " " << i;
  }
}

}  // namespace
}  // namespace frustra
