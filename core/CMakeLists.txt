# depostress_core: the production path (never deal.II). depostress: the CLI.
add_library(depostress_core
  common/parallel.cpp
  common/types.cpp
  scene/scene.cpp
  scene/toml_reader.cpp
  scene/scene_parser.cpp
  particles/particle_set.cpp
  particles/sources.cpp
  neighbors/neighbor_list.cpp
  dynamics/contact_loops.cpp
  dynamics/force_model.cpp
  dynamics/phi_integrator.cpp
  dynamics/simulation.cpp
  substrate/stress_tensor.cpp
  substrate/superposition.cpp
  substrate/volume_metric.cpp
  substrate/fft_plane.cpp
  substrate/patch_kernels.cpp
  substrate/layer_kernels.cpp
  substrate/layer_plane.cpp
  io/hdf5_file.cpp
  io/csv.cpp
  io/run_writer.cpp
  io/run_reader.cpp
  io/output_path.cpp
  io/checkpoint_file.cpp
  pipeline/validity.cpp
  pipeline/evaluation_sets.cpp
  pipeline/frame_stress.cpp
  pipeline/progress.cpp
  pipeline/run.cpp
  sweep/sweep_spec.cpp
  sweep/sweep_runner.cpp
)
add_library(depostress::core ALIAS depostress_core)
target_include_directories(depostress_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(depostress_core SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(depostress_core PUBLIC
  Eigen3::Eigen tomlplusplus::tomlplusplus OpenMP::OpenMP_CXX MPI::MPI_C ${HDF5_C_LIBRARIES} PkgConfig::FFTW3)
target_compile_definitions(depostress_core PUBLIC ${HDF5_DEFINITIONS} EIGEN_DONT_PARALLELIZE)
set_source_files_properties(sweep/sweep_runner.cpp PROPERTIES
  COMPILE_DEFINITIONS DEPOSTRESS_PLOT_SWEEP="${PROJECT_SOURCE_DIR}/scripts/plot_sweep.py")
depostress_target_defaults(depostress_core)

# Large blocks on transparent huge pages (see the file); for the executables only.
add_library(depostress_huge_pages OBJECT common/huge_page_allocation.cpp)
depostress_target_defaults(depostress_huge_pages)

add_executable(depostress cli/main.cpp)
target_link_libraries(depostress PRIVATE depostress_core depostress_huge_pages CLI11::CLI11)
target_compile_definitions(depostress PRIVATE DEPOSTRESS_VERSION="${PROJECT_VERSION}")
depostress_target_defaults(depostress)
