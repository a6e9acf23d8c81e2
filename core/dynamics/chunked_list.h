// The list of touching pair candidates of one evaluation, as the threads leave it: chunk c holds
// its entries at positions [first, first + count) of the list array, chunks in order. An entry's
// ordinal counts the entries before it over the chunks; entries are candidate indices k in
// increasing order, so in row order (row[k] = i < col[k] = j, neighbors/neighbor_list.h).
#pragma once

#include <algorithm>
#include <utility>

namespace depostress {

// (first entry, count) of one chunk's part of the list.
using ListChunk = std::pair<int, int>;

struct ChunkedList {
  const int* list;
  const ListChunk* chunks;
  int n_chunks;

  int size() const {
    int total = 0;
    for (int c = 0; c < n_chunks; ++c) total += chunks[c].second;
    return total;
  }
  // Calls f(a_begin, a_end) for the runs of positions holding the ordinals [o_begin, o_end), in order.
  template <class F>
  void for_runs(int o_begin, int o_end, const F& f) const {
    for (int c = 0, o = 0; c < n_chunks && o < o_end; o += chunks[c].second, ++c) {
      const int lo = std::max(o_begin, o), hi = std::min(o_end, o + chunks[c].second);
      if (lo < hi) f(chunks[c].first + lo - o, chunks[c].first + hi - o);
    }
  }
  // Ordinal of the first entry whose row is >= p (the entries of particles [0, p) come before it).
  int first_of_row(const int* row, int p) const {
    int o = 0;
    for (int c = 0; c < n_chunks; o += chunks[c].second, ++c) {
      const int* first = list + chunks[c].first;
      const int* last = first + chunks[c].second;
      if (first == last || row[last[-1]] < p) continue;
      return o + static_cast<int>(std::partition_point(first, last, [&](int k) { return row[k] < p; }) - first);
    }
    return o;
  }
};

}  // namespace depostress
