cmake_minimum_required(VERSION 3.20)
# docs/scene-reference.md must be what `depostress scene-reference` prints from the parser's key
# table (core/scene/scene_keys.cpp). Run as: cmake -DEXE=... -DDOC=... -P check_scene_reference.cmake
execute_process(COMMAND ${EXE} scene-reference OUTPUT_VARIABLE generated RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${EXE} scene-reference exited with ${rc}")
endif()
file(READ ${DOC} on_disk)
if(NOT generated STREQUAL on_disk)
  string(LENGTH "${generated}" n_generated)
  string(LENGTH "${on_disk}" n_on_disk)
  message(FATAL_ERROR "docs/scene-reference.md (${n_on_disk} characters) differs from the parser's key table "
                      "(${n_generated} characters). Regenerate it from the source folder with\n"
                      "  build/core/depostress scene-reference > docs/scene-reference.md\n"
                      "and commit it with the change to core/scene/scene_keys.cpp.")
endif()
message(STATUS "docs/scene-reference.md matches the parser's key table")
