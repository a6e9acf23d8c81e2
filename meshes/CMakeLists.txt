# gmsh meshes of the FEM reference, made at build time from the .geo sources (Debian's gmsh).
# block_test.msh: the 20a x 20a x 10a block of the FEM tests (a = 0.01 m), graded toward the centre.
find_program(GMSH_EXECUTABLE gmsh)
set(GMSH_EXECUTABLE ${GMSH_EXECUTABLE} PARENT_SCOPE)
if(NOT GMSH_EXECUTABLE)
  message(STATUS "gmsh not found: the gmsh-mesh FEM tests are skipped")
  return()
endif()
set(DEPOSTRESS_TEST_MESH ${CMAKE_CURRENT_BINARY_DIR}/block_test.msh PARENT_SCOPE)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/block_test.msh
  COMMAND ${GMSH_EXECUTABLE} -3 ${CMAKE_CURRENT_SOURCE_DIR}/block.geo -format msh22 -v 2
          -setnumber L 0.2 -setnumber H 0.1 -setnumber n 8 -setnumber nz 4
          -o ${CMAKE_CURRENT_BINARY_DIR}/block_test.msh
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/block.geo
  COMMENT "gmsh: meshes/block.geo -> block_test.msh")
add_custom_target(fem_meshes ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/block_test.msh)
