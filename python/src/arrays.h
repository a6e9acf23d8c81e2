// numpy arrays that own a std::vector's buffer (moved in, no copy).
#pragma once

#include <pybind11/numpy.h>

#include <vector>

namespace depostress::python {

template <class T>
pybind11::array_t<T> to_numpy(std::vector<T>&& data, std::vector<pybind11::ssize_t> shape) {
  auto* owned = new std::vector<T>(std::move(data));
  pybind11::capsule owner(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return pybind11::array_t<T>(shape, owned->data(), owner);
}

}  // namespace depostress::python
