// Items grouped by an integer key as compressed rows (a counting sort):
// the meshes' point-to-cell and point-to-edge tables, a plan's members.
#pragma once

#include <cstddef>
#include <cstdint>
#include <numeric>
#include <vector>

namespace animgc
{

/// Key k's items are items[offsets[k] .. offsets[k + 1]), in the order
/// visit gave them. visit(emit) calls emit(key, item) for every item, with
/// key in [0, keys); it is called twice (to count, then to fill) and must
/// give the same items both times.
template <typename Item, typename Visit>
void GroupByKey(std::size_t keys, const Visit& visit, std::vector<std::int64_t>& offsets, std::vector<Item>& items)
{
  offsets.assign(keys + 1, 0);
  visit([&offsets](std::size_t key, const Item&) { ++offsets[key + 1]; });
  std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
  items.resize(static_cast<std::size_t>(offsets.back()));
  std::vector<std::int64_t> next(offsets.begin(), offsets.end() - 1);
  visit([&next, &items](std::size_t key, const Item& item) { items[static_cast<std::size_t>(next[key]++)] = item; });
}

} // namespace animgc
