# depostress_core: the production path (never deal.II). depostress: the CLI.
add_library(depostress_core
  common/parallel.cpp
  common/types.cpp
  scene/scene.cpp
  scene/toml_reader.cpp
  scene/scene_parser.cpp
  scene/scene_keys.cpp
  particles/particle_set.cpp
  particles/sources.cpp
  neighbors/neighbor_list.cpp
  dynamics/contact_history.cpp
  dynamics/contact_loops.cpp
  dynamics/deterministic_reduction.cpp
  dynamics/force_model.cpp
  dynamics/phi_integrator.cpp
  dynamics/simulation.cpp
  substrate/stress_tensor.cpp
  substrate/superposition.cpp
  substrate/volume_metric.cpp
  substrate/fft_plane.cpp
  substrate/real_fft2d.cpp
  substrate/patch_kernels.cpp
  substrate/layer_kernels.cpp
  substrate/layer_stack.cpp
  substrate/stack_kernels.cpp
  substrate/layer_plane.cpp
  io/hdf5_file.cpp
  io/csv.cpp
  io/run_writer.cpp
  io/run_reader.cpp
  io/output_path.cpp
  io/checkpoint_file.cpp
  io/run_layout.cpp
  io/disk_room.cpp
  pipeline/validity.cpp
  pipeline/evaluation_sets.cpp
  pipeline/frame_stress.cpp
  substrate/substrate_model.cpp
  pipeline/progress.cpp
  pipeline/run.cpp
  pipeline/realization_observer.cpp
  pipeline/run_lock.cpp
  pipeline/memory_estimate.cpp
  pipeline/restress.cpp
  sweep/sweep_spec.cpp
  sweep/sweep_runner.cpp
)
add_library(depostress::core ALIAS depostress_core)
set_target_properties(depostress_core PROPERTIES EXPORT_NAME core)
# Installed headers sit under include/depostress/ with core/'s layout, so their own includes
# ("common/types.h") resolve there and a user writes <depostress/substrate/superposition.h>.
target_include_directories(depostress_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/depostress>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Public: what the headers include (Eigen, toml++, OpenMP, HDF5's C API, whose parallel flavour's
# H5public.h includes mpi.h: hence MPI). Private: FFTW lives in .cpp files only.
target_link_libraries(depostress_core PUBLIC Eigen3::Eigen tomlplusplus::tomlplusplus OpenMP::OpenMP_CXX hdf5::hdf5
                                             MPI::MPI_C
                                      PRIVATE PkgConfig::FFTW3)
target_compile_definitions(depostress_core PUBLIC EIGEN_DONT_PARALLELIZE)
# The sweep finds its plot script at ../share/depostress/ of the executable (sweep/sweep_runner.cpp).
configure_file(${PROJECT_SOURCE_DIR}/scripts/plot_sweep.py ${PROJECT_BINARY_DIR}/share/depostress/plot_sweep.py COPYONLY)
depostress_target_defaults(depostress_core)

# Large blocks on transparent huge pages, freed blocks kept for reuse (see the files); for the
# executables only.
add_library(depostress_huge_pages OBJECT common/huge_page_allocation.cpp common/allocator_tuning.cpp)
depostress_target_defaults(depostress_huge_pages)

add_executable(depostress cli/main.cpp)
target_link_libraries(depostress PRIVATE depostress_core depostress_huge_pages CLI11::CLI11)
target_compile_definitions(depostress PRIVATE DEPOSTRESS_VERSION="${PROJECT_VERSION}")
depostress_target_defaults(depostress)

install(TARGETS depostress_core EXPORT depostress-targets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS depostress RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/depostress
        FILES_MATCHING PATTERN "*.h" PATTERN "cli" EXCLUDE)
install(FILES ${PROJECT_SOURCE_DIR}/scripts/plot_sweep.py DESTINATION ${CMAKE_INSTALL_DATADIR}/depostress)
