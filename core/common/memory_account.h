// The bytes a run's arrays hold, array by array, from their lengths and capacities (element size
// x count): the accounting of the DEM's memory per particle (verification/benchmarks/RESULTS.md,
// "Memory per particle"), which `depostress_bench_scale` prints beside the measured VmHWM.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace depostress {

struct ArrayBytes {
  std::string name;
  std::size_t used = 0;      // [bytes] size() x sizeof(T)
  std::size_t reserved = 0;  // [bytes] capacity() x sizeof(T): what the allocation holds
};

struct MemoryAccount {
  std::vector<ArrayBytes> arrays;

  template <class T, class A>
  void add(const std::string& name, const std::vector<T, A>& v) {
    arrays.push_back({name, v.size() * sizeof(T), v.capacity() * sizeof(T)});
  }
  std::size_t used() const {
    std::size_t total = 0;
    for (const ArrayBytes& a : arrays) total += a.used;
    return total;
  }
  std::size_t reserved() const {
    std::size_t total = 0;
    for (const ArrayBytes& a : arrays) total += a.reserved;
    return total;
  }
};

}  // namespace depostress
