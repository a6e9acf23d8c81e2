# The deal.II FEM reference (optional: ON when deal.II is found). Never linked into core.
find_package(deal.II 9.3 REQUIRED HINTS /usr/share/deal.II/cmake /usr/lib/x86_64-linux-gnu/cmake/deal.II)

add_library(depostress_fem block_elasticity.cpp compare_metrics.cpp estimate.cpp layer_solution.cpp run_comparison.cpp
            substrate_file.cpp)
add_library(depostress::fem ALIAS depostress_fem)
set_target_properties(depostress_fem PROPERTIES EXPORT_NAME fem)
target_include_directories(depostress_fem PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                                 $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/depostress/fem>)
target_link_libraries(depostress_fem depostress_core)  # plain signature: deal_ii_setup_target uses it
deal_ii_setup_target(depostress_fem)
# deal.II's own headers do not pass -Wshadow/-Wpedantic cleanly: warnings on, not errors.
target_compile_options(depostress_fem PRIVATE -Wall -Wextra)

add_executable(depostress-fem main.cpp)
target_link_libraries(depostress-fem depostress_fem CLI11::CLI11)
deal_ii_setup_target(depostress-fem)

install(TARGETS depostress_fem EXPORT depostress-fem-targets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS depostress-fem RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/depostress/fem
        FILES_MATCHING PATTERN "*.h")
install(EXPORT depostress-fem-targets NAMESPACE depostress:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/depostress)
