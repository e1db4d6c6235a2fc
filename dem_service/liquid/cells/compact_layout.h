#pragma once
// The storage order of a CGAL Compact_container (the vertices, faces or cells of a
// triangulation): its capacity, which slots are free and the order of its free list. A
// container rebuilt from it allocates, iterates and reuses slots exactly as the original did, so
// a triangulation restored from a checkpoint continues bit for bit: the liquid cells are
// numbered in storage order, and the flips, removals and insertions of later updates take the
// free slots in the order of the free list. (A copy of a CGAL triangulation keeps the elements
// but packs them and forgets the free list: its cells come out in another order, and sums over
// them differ in the last bits.)
//
// It reads the type bits the container keeps in each element's for_compact_container() (0 used,
// 2 free with the next free element's address above them), and rebuild() checks that it made
// the same layout (std::logic_error otherwise). Header-only; included by the CGAL .cc files.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "dem_service/state/state_file.h"

namespace mushy::dem::liquid {

struct CompactLayout {
  std::size_t capacity = 0;
  std::vector<int> free_order;                 // the free list, from its head
  std::vector<char> free;                      // per slot
  std::unordered_map<const void*, int> slots;  // element address → slot (of() only)

  bool is_free(int i) const { return free[static_cast<std::size_t>(i)] != 0; }
  // Whether `slot` names a used element (any int: a state file's number is checked here).
  bool holds(int slot) const {
    return slot >= 0 && static_cast<std::size_t>(slot) < capacity && !is_free(slot);
  }
  int slot(const void* element) const {
    const auto it = slots.find(element);
    if (it == slots.end()) throw std::logic_error("CompactLayout: not an element of the container");
    return it->second;
  }

  template <class CC>
  static CompactLayout of(const CC& cc) {
    CompactLayout l;
    l.capacity = cc.capacity();
    l.free.assign(l.capacity, 0);
    std::vector<int> next(l.capacity, -1);
    std::vector<char> pointed(l.capacity, 0);
    for (std::size_t i = 0; i < l.capacity; ++i) l.slots.emplace(&cc[i], static_cast<int>(i));
    for (std::size_t i = 0; i < l.capacity; ++i) {
      const auto bits = reinterpret_cast<std::uintptr_t>(cc[i].for_compact_container());
      if ((bits & 3u) != kFree) continue;
      l.free[i] = 1;
      const void* nxt = reinterpret_cast<const void*>(bits & ~std::uintptr_t{3});
      if (nxt != nullptr) {
        next[i] = l.slot(nxt);
        pointed[static_cast<std::size_t>(next[i])] = 1;
      }
    }
    int head = -1;
    for (std::size_t i = 0; i < l.capacity; ++i)
      if (l.free[i] && !pointed[i]) head = static_cast<int>(i);
    for (int k = head; k >= 0; k = next[static_cast<std::size_t>(k)]) l.free_order.push_back(k);
    if (l.free_order.size() !=
        static_cast<std::size_t>(std::count(l.free.begin(), l.free.end(), 1)))
      throw std::logic_error("CompactLayout: the free list is not one chain");
    return l;
  }

  void write(StateWriter& w) const {
    w.put_u64(capacity);
    w.put_ints(free_order);
  }

  static CompactLayout read(StateReader& r, const char* what) {
    CompactLayout l;
    l.capacity = r.get_count(what, 1);
    l.free_order = r.get_ints(what);
    l.free.assign(l.capacity, 0);
    for (const int k : l.free_order) {
      if (k < 0 || static_cast<std::size_t>(k) >= l.capacity || l.free[static_cast<std::size_t>(k)])
        r.fail(std::string(what) + ": the free list names slot " + std::to_string(k) +
               " twice or outside the capacity " + std::to_string(l.capacity));
      l.free[static_cast<std::size_t>(k)] = 1;
    }
    return l;
  }

  // For every used slot i of this layout, refs[stride * i + first .. + count) must each name a
  // used slot of `target` or be -1 (none); r.fail("<what>: a slot that holds no element")
  // otherwise. The one check of a state file's cross references, 2D and 3D alike.
  void check_references(StateReader& r, const std::vector<int>& refs, std::size_t stride,
                        std::size_t first, std::size_t count, const CompactLayout& target,
                        const char* what) const {
    for (std::size_t i = 0; i < capacity; ++i) {
      if (is_free(static_cast<int>(i))) continue;
      for (std::size_t j = first; j < first + count; ++j) {
        const int slot = refs[stride * i + j];
        if (slot != -1 && !target.holds(slot))
          r.fail(std::string(what) + ": a slot that holds no element");
      }
    }
  }

  // Empties cc and gives it this layout; the used slots hold default elements, returned by slot.
  template <class CC>
  std::vector<typename CC::iterator> rebuild(CC& cc) const {
    cc.clear();
    cc.reserve(capacity);  // the same blocks as the original's allocations, all free in order
    std::vector<typename CC::iterator> at;
    at.reserve(capacity);
    for (std::size_t i = 0; i < capacity; ++i) at.push_back(cc.emplace());
    // Freed last-first, so that the head is freed last and the list runs as it did.
    for (std::size_t k = free_order.size(); k-- > 0;)
      cc.erase(at[static_cast<std::size_t>(free_order[k])]);
    const CompactLayout made = of(cc);
    bool same = made.capacity == capacity && made.free_order == free_order;
    for (std::size_t i = 0; same && i < capacity; ++i)
      same = made.slot(&*at[i]) == static_cast<int>(i);
    if (!same) throw std::logic_error("CompactLayout: the rebuilt container has another layout");
    return at;
  }

  static constexpr std::uintptr_t kFree = 2;  // Compact_container's type FREE
};

}  // namespace mushy::dem::liquid
