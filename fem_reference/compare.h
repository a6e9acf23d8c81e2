// `depostress-fem compare`: the FEM block loaded, frame by frame, with the contact loads stored in a
// run.h5, against the half-space superposition stored in the same file, on every evaluation set.
#pragma once

#include "block_elasticity.h"

#include <string>
#include <vector>

namespace depostress::fem {

struct CompareOptions {
  std::string run_path, output_dir;
  std::vector<int> frames;          // empty: the last frame
  double depth = 0.0;               // [m] block depth (0: the scene's substrate.thickness)
  unsigned int base_cells = 0;      // 0: cells of about half the depth
  double cell_size = 0.0;           // [m] refinement target near loads (0: depth / 4)
  unsigned int refinements = 2;
  BottomSupport bottom = BottomSupport::Clamped;
  PatchProfile profile = PatchProfile::Uniform;
  unsigned int degree = 2;
  std::string mesh_file;            // gmsh block instead of the generated one
  unsigned int kelly_cycles = 0;
  double kelly_fraction = 0.3;
  bool write_vtu = false;           // OUTPUT_DIR/fem_FFFF.pvtu per frame
};

// Writes OUTPUT_DIR/compare.h5 and OUTPUT_DIR/summary.csv and prints the summary table.
// Collective under MPI: every rank builds and solves its part of the block; rank 0 writes and prints.
void compare_run(const CompareOptions& options);

}  // namespace depostress::fem
