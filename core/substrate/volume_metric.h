// Volume metric (24): <s':s'>_Omega = sqrt( (1/|Omega|) int_Omega s':s' dV ) over a box target
// zone, by the midpoint rule on nx x ny x nz cells (second-order; convergence shown in tests).
#pragma once

#include "common/contact_load.h"
#include "common/types.h"
#include "substrate/stress_tensor.h"

#include <cstddef>
#include <vector>

namespace depostress {

struct BoxZone {
  double x_min, x_max, y_min, y_max, depth_min, depth_max;  // [m], depth into the substrate
  int nx, ny, nz;
};

// Cell midpoints (x, y, depth), x fastest.
std::vector<Vec3> midpoints(const BoxZone& box);

// (24) from the values of s':s' at the midpoints (all cells have the same volume).
double volume_metric_from_energy(const std::vector<double>& dev_energy);

// (24) by the midpoint rule, the one sum every path takes (the model's direct sums and FFT
// layers, volume_metric below): the box's nz layers of cell stresses added one at a time, each
// ny rows of nx cells, row r starting at first + r * row_stride (a layer inside a wider grid).
class VolumeMetricSum {
 public:
  explicit VolumeMetricSum(const BoxZone& box) : box_(box) {}
  void add_layer(const Stress* first, std::size_t row_stride);
  // Throws std::logic_error unless exactly nz layers were added.
  double value() const;

 private:
  BoxZone box_;
  int layers_ = 0;
  double sum_ = 0.0;  // of s':s' over the cells added
};

// (24) for point loads, evaluated directly.
double volume_metric(const ContactLoads& loads, const BoxZone& box, double nu);

// The half-space stresses of normal point loads at the box's cell midpoints (midpoints' order),
// each load's term in single precision, summed in single precision over blocks of 256 loads and
// in double across blocks: twice the load-point pairs per SIMD instruction of
// superpose_point_loads, within 2e-6 of the box's peak stress of it (3.0e-7 measured, 7.7e-7
// in a build without SIMD clones; tests/unit/test_volume_metric.cpp), where (24)'s own midpoint
// rule is ~2.5 % off on the paper's box. For (24) only, never a stored map.
// single_precision_suits() says when it applies: point loads normal to the surface, cells no
// shallower than 1e-5 m and forces below 1e10 N (far from float's range; beyond them,
// superpose_point_loads).
std::vector<Stress> box_normal_stresses_single(const ContactLoads& loads, const BoxZone& box, double nu);
bool single_precision_suits(const ContactLoads& loads, const BoxZone& box);

}  // namespace depostress
