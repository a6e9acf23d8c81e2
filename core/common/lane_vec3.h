// A 3-vector of plain doubles for the SIMD contact loops, with the few Eigen-style members the
// contact laws use (x(), dot, norm, squaredNorm, cross, Zero). Why not Eigen's Vector3d there:
// Eigen evaluates fixed-size expressions with its own SSE packets, which turns each lane's
// temporaries into memory objects and keeps GCC from vectorizing across loop iterations. The laws
// are templates over the vector type, so the unit tests call them with Eigen vectors and the
// loops with this one: one formula, two callers.
#pragma once

#include "common/types.h"

#include <cmath>
#include <vector>

namespace depostress {

struct LaneVec3 {
  double vx = 0.0, vy = 0.0, vz = 0.0;

  LaneVec3() = default;
  LaneVec3(double a, double b, double c) : vx(a), vy(b), vz(c) {}
  static LaneVec3 Zero() { return {}; }

  double x() const { return vx; }
  double y() const { return vy; }
  double z() const { return vz; }
  double dot(const LaneVec3& o) const { return vx * o.vx + vy * o.vy + vz * o.vz; }
  double squaredNorm() const { return dot(*this); }
  double norm() const { return std::sqrt(squaredNorm()); }
  LaneVec3 cross(const LaneVec3& o) const {
    return {vy * o.vz - vz * o.vy, vz * o.vx - vx * o.vz, vx * o.vy - vy * o.vx};
  }
  LaneVec3& operator+=(const LaneVec3& o) { return vx += o.vx, vy += o.vy, vz += o.vz, *this; }
  LaneVec3& operator-=(const LaneVec3& o) { return vx -= o.vx, vy -= o.vy, vz -= o.vz, *this; }
};

inline LaneVec3 operator+(const LaneVec3& a, const LaneVec3& b) { return {a.vx + b.vx, a.vy + b.vy, a.vz + b.vz}; }
inline LaneVec3 operator-(const LaneVec3& a, const LaneVec3& b) { return {a.vx - b.vx, a.vy - b.vy, a.vz - b.vz}; }
inline LaneVec3 operator-(const LaneVec3& a) { return {-a.vx, -a.vy, -a.vz}; }
inline LaneVec3 operator*(double s, const LaneVec3& a) { return {s * a.vx, s * a.vy, s * a.vz}; }
inline LaneVec3 operator*(const LaneVec3& a, double s) { return s * a; }

// A Vec3 array as 3 n doubles (Eigen's Vector3d is exactly three doubles), for the SIMD loops.
template <class A>
const double* raw(const std::vector<Vec3, A>& a) { return a.empty() ? nullptr : a.front().data(); }
template <class A>
double* raw(std::vector<Vec3, A>& a) { return a.empty() ? nullptr : a.front().data(); }

}  // namespace depostress
