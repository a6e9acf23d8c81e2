// Study: FFT plane path against the direct sum, by depth and near-field correction radius.
// Prints error and time; figures are recorded in verification/benchmarks/RESULTS.md.
#include "substrate/fft_plane.h"
#include "substrate/superposition.h"
#include <cstdio>
#include <cmath>
#include <chrono>
namespace ds = depostress;
int main() {
  ds::ContactLoads loads(2000);
  for (int k = 0; k < 2000; ++k) { double r = 1.2*std::sqrt((k+0.5)/2000), th = 2.399963*k;
    loads[k].position = ds::Vec2(r*std::cos(th), r*std::sin(th)); loads[k].force = ds::Vec3(0.3*std::sin(7.0*k), 0.3*std::cos(5.0*k), 10+3*std::sin(3.0*k)); }
  for (double depth : {0.05, 0.5}) for (double rc : {0.0, 3.0, 6.0, 10.0}) {
    int n = 128; double h = 3.0/(n-1);
    ds::FftPlane p(ds::PlaneGrid{-1.5,-1.5,h,h,n,n,depth}, 0.3, rc);
    auto t0 = std::chrono::steady_clock::now();
    auto a = p.evaluate(loads);
    double ms = std::chrono::duration<double>(std::chrono::steady_clock::now()-t0).count()*1e3;
    std::vector<ds::Vec3> pts; for (int j=0;j<n;++j) for (int i=0;i<n;++i) pts.emplace_back(-1.5+i*h,-1.5+j*h,depth);
    auto b = ds::superpose_point_loads(loads, pts, 0.3);
    double e=0, m=0, en=0, mn=0; for (size_t k=0;k<a.size();++k){ for(int c=0;c<6;++c){e=std::max(e,std::abs(a[k].data()[c]-b[k].data()[c])); m=std::max(m,std::abs(b[k].data()[c]));}
      en=std::max(en,std::abs(ds::deviatoric_norm(a[k])-ds::deviatoric_norm(b[k]))); mn=std::max(mn,ds::deviatoric_norm(b[k])); }
    std::printf("128^2 h=%.4f depth=%.2f rc=%4.1f h: max comp err/peak %.2e  dev_norm err/peak %.2e  time %.1f ms\n", h, depth, rc, e/m, en/mn, ms);
  }
}
