# The Python module `import depostress`: a pybind11 extension (depostress._core) over the core
# library plus a pure-Python package around it. The build tree holds an importable copy in
# build/python/depostress/ (PYTHONPATH=build/python); cmake --install puts it in
# PREFIX/lib/python3/dist-packages/depostress (component "python").

# The extension is a shared object, so the static core it links must be position independent.
# -fno-semantic-interposition keeps what PIC would otherwise cost the core's inner loops: calls
# between its own functions in one translation unit stay inlinable, as in the executables.
set_target_properties(depostress_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(depostress_core PRIVATE -fno-semantic-interposition)

set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)  # pybind11 would add -flto otherwise: slower links, same code
pybind11_add_module(depostress_python MODULE
  src/module.cpp
  src/errors.cpp
  src/scene_binding.cpp
  src/run_binding.cpp
  src/run_file_binding.cpp
  src/stress_binding.cpp
)
target_link_libraries(depostress_python PRIVATE depostress_core)
target_compile_definitions(depostress_python PRIVATE DEPOSTRESS_VERSION="${PROJECT_VERSION}")
set_target_properties(depostress_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/depostress)
depostress_target_defaults(depostress_python)

# The pure-Python part and the type stub, copied beside the extension (re-copied when they change).
set(DEPOSTRESS_PYTHON_FILES __init__.py __init__.pyi py.typed _errors.py _scene.py _run.py _arrays.py)
foreach(f ${DEPOSTRESS_PYTHON_FILES})
  configure_file(depostress/${f} ${CMAKE_CURRENT_BINARY_DIR}/depostress/${f} COPYONLY)
endforeach()

set(DEPOSTRESS_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where cmake --install puts the depostress package, relative to the prefix")
install(TARGETS depostress_python LIBRARY DESTINATION ${DEPOSTRESS_PYTHON_INSTALL_DIR}/depostress COMPONENT python)
list(TRANSFORM DEPOSTRESS_PYTHON_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/depostress/ OUTPUT_VARIABLE _py_sources)
install(FILES ${_py_sources} DESTINATION ${DEPOSTRESS_PYTHON_INSTALL_DIR}/depostress COMPONENT python)

if(DEPOSTRESS_BUILD_TESTS)
  # pytest with Debian's python3-pytest; each file is one ctest. Scratch folders go under the
  # build tree and are removed by the tests (python/tests/conftest.py); no cache, no bytecode.
  set(_env PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR} DEPOSTRESS_EXE=$<TARGET_FILE:depostress>
           DEPOSTRESS_SOURCE_DIR=${PROJECT_SOURCE_DIR} DEPOSTRESS_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/test_tmp
           PYTHONDONTWRITEBYTECODE=1 OMP_WAIT_POLICY=passive MPLBACKEND=Agg)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/test_tmp)
  foreach(t scene:unit stress:unit run_file:integration run:integration interrupt:integration)
    string(REPLACE ":" ";" _t ${t})
    list(GET _t 0 _name)
    list(GET _t 1 _label)
    add_test(NAME python_${_name}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_${_name}.py)
    set_tests_properties(python_${_name} PROPERTIES LABELS ${_label} TIMEOUT 300 ENVIRONMENT "${_env}")
  endforeach()
  # The quick start of examples/python/ (the paper scene for 0.5 s, its top map as a PNG).
  add_test(NAME python_quickstart
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/quickstart.py
                   ${CMAKE_CURRENT_BINARY_DIR}/quickstart)
  set_tests_properties(python_quickstart PROPERTIES LABELS integration TIMEOUT 600 ENVIRONMENT "${_env}")
  # The installed package: cmake --install of the "python" component into a fresh prefix, then
  # `import depostress` from there (as tests/package/consumer_test.sh does for the C++ package).
  add_test(NAME python_package COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/install_test.sh ${PROJECT_BINARY_DIR}
                                       ${Python3_EXECUTABLE} ${DEPOSTRESS_PYTHON_INSTALL_DIR})
  set_tests_properties(python_package PROPERTIES LABELS integration TIMEOUT 300)
endif()
