// Degenerate scenes on purpose: valid glTF 2.0 files whose geometry sits on a
// coarse grid, so that what is rare in real scenes (coplanar and coincident
// triangles, shared edges and T-junctions, a light in the plane of a wall or on
// a surface, mirrors facing each other, glass resting on a floor, vertex
// normals leaning all but into their triangle's plane) is the common case. frustra-fuzzgen writes them, the fuzz targets build them from their
// bytes, and bench/robustness runs them under each kernel.
//
// A scene is a function of a sequence of choices (Choices): a seeded generator
// gives one scene per seed; the fuzzer's bytes give one scene per input, so
// libFuzzer's mutations move through the space of scenes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace frustra {

// The source of every choice a generator makes.
class Choices {
 public:
  virtual ~Choices() = default;
  virtual std::uint32_t next() = 0;
  // A whole number in [0, n), n >= 1.
  int below(int n) { return int(next() % std::uint32_t(n)); }
  bool coin() { return below(2) == 1; }
};

// Choices from a seed (SplitMix64): the same seed, the same scene, anywhere.
class SeededChoices final : public Choices {
 public:
  explicit SeededChoices(std::uint64_t seed) : state_(seed) {}
  std::uint32_t next() override;

 private:
  std::uint64_t state_;
};

// Choices read from bytes, one per byte; past the end every choice is 0.
class ByteChoices final : public Choices {
 public:
  ByteChoices(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::uint32_t next() override { return pos_ < size_ ? data_[pos_++] : 0u; }

 private:
  const std::uint8_t* data_;
  std::size_t size_, pos_ = 0;
};

enum class DegenerateKind {
  Soup,     // a handful of triangles of every material on the grid, a light on it
  Tiles,    // a tiled floor and walls with shared edges and T-junctions; lights in their planes
  Mirrors,  // a box of facing and corner mirrors (loops) around a light
  Glass,    // glass boxes resting on a floor, nested and sharing faces
  Scales,   // coordinates from 1e-6 to 1e6 in one scene
  Smooth,   // smooth mirrors and glass: vertex normals that lean, to their triangle's plane and past it
};
inline constexpr DegenerateKind kAllDegenerateKinds[] = {DegenerateKind::Soup,   DegenerateKind::Tiles,
                                                          DegenerateKind::Mirrors, DegenerateKind::Glass,
                                                          DegenerateKind::Scales, DegenerateKind::Smooth};

const char* to_string(DegenerateKind kind);
// "soup", "tiles", "mirrors", "glass", "scales" or "smooth".
std::optional<DegenerateKind> parse_degenerate_kind(std::string_view name);

// A self-contained .gltf (JSON, buffer embedded as a data URI) with one camera,
// radiometric light units (see LightUnits), meant to be loaded with
// LoadOptions{LightUnits::Radiometric}.
std::string generate_degenerate_gltf(DegenerateKind kind, Choices& choices);

}  // namespace frustra
