// Where the light pass writes its footprints (internal: a FootprintList is
// what the library hands out).
#pragma once

#include "frustra/footprints.h"

#include <cstddef>
#include <memory>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

namespace frustra {

// Where footprints are written: each one, with its pieces, its section, its
// medium entry and its beam's id, in one stretch of a block, never moved or
// freed until the arena (or the list it is handed to) goes. The light pass
// keeps one per thread. Its output is long-lived and arrives in small pieces
// between the splits' short-lived buffers: held in allocations of their own,
// those pinned as much free memory again as the output (a 1M-triangle scene).
class FootprintArena {
 public:
  FootprintArena() = default;
  // A moved-from arena is empty: its open block went with the blocks.
  FootprintArena(FootprintArena&& o) noexcept { *this = std::move(o); }
  FootprintArena& operator=(FootprintArena&& o) noexcept {
    blocks_ = std::move(o.blocks_);
    o.blocks_.clear();
    next_ = std::exchange(o.next_, nullptr);
    end_ = std::exchange(o.end_, nullptr);
    next_block_ = std::exchange(o.next_block_, kFirstBlock);
    reserved_ = std::exchange(o.reserved_, 0);
    used_total_ = std::exchange(o.used_total_, 0);
    return *this;
  }

  // A copy of `record` whose views point at copies of the rest, here.
  const Footprint& add(const Footprint& record, std::string_view beam, PolygonView section, PolygonView source,
                       const PointPlane* medium_entry, std::span<const ConvexPolygon> pieces);

  // Bytes taken from the allocator, and of those, bytes in use.
  std::size_t reserved_bytes() const { return reserved_; }
  std::size_t used_bytes() const { return used_total_; }

 private:
  // Blocks grow from the first size to the largest by doubling; a footprint
  // bigger than that has a block of its own.
  static constexpr std::size_t kFirstBlock = std::size_t(64) << 10;
  static constexpr std::size_t kLargestBlock = std::size_t(4) << 20;

  std::byte* take(std::size_t bytes);

  std::vector<std::unique_ptr<std::byte[]>> blocks_;
  std::byte* next_ = nullptr;  // free space in the last block: [next_, end_)
  std::byte* end_ = nullptr;
  std::size_t next_block_ = kFirstBlock;
  std::size_t reserved_ = 0, used_total_ = 0;
};

// The list of the footprints `items` (in this order), which lie in `arenas`:
// it takes those over.
FootprintList footprint_list(std::vector<const Footprint*> items, std::vector<FootprintArena> arenas);

}  // namespace frustra
