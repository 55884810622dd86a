# The Python module `vtolkit`: the compiled part vtolkit._core (pybind11) and the pure-Python
# package beside it. Both land in ${CMAKE_CURRENT_BINARY_DIR}/vtolkit at build time, so the build
# tree is importable with PYTHONPATH=<build>/python (scripts/env.sh exports it), and
# `cmake --install <build> --prefix P` installs the package into P/${VTOLKIT_PYTHON_INSTALL_DIR}.
#
# Only Debian's packages are used (pybind11-dev, python3-dev, python3-numpy, python3-matplotlib,
# python3-yaml, python3-pytest) with Debian's interpreter ${VTOLKIT_PYTHON}: never pip.

set(Python3_EXECUTABLE ${VTOLKIT_PYTHON})
find_package(Python3 REQUIRED COMPONENTS Interpreter Development)
find_package(pybind11 CONFIG REQUIRED)

set(VTOLKIT_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Directory under the install prefix for the vtolkit package (Debian's layout)")

set(VTOLKIT_PY_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/vtolkit)

# --- compiled part -----------------------------------------------------------------------------
# NO_EXTRAS: no -flto (the static vtolkit_app is not LTO-built; lto-wrapper warns) and no strip.
pybind11_add_module(vtolkit_python MODULE NO_EXTRAS src/core_module.cpp)
target_link_libraries(vtolkit_python PRIVATE vtolkit_app vtolkit_warnings)
set_target_properties(vtolkit_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${VTOLKIT_PY_PACKAGE_DIR})

# --- pure-Python part, copied beside the extension at build time ---------------------------------
set(VTOLKIT_PY_SOURCES
  vtolkit/__init__.py
  vtolkit/_campaign.py
  vtolkit/_progress.py
  vtolkit/_errors.py
  vtolkit/_scenario.py
  vtolkit/_result.py
  vtolkit/_controller.py
  vtolkit/_model.py
  vtolkit/_state.py
  vtolkit/plot.py)
set(VTOLKIT_PY_COPIES)
foreach(f IN LISTS VTOLKIT_PY_SOURCES)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${f})
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/${f} ${out}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f}
    COMMENT "Copying python/${f} into the build tree")
  list(APPEND VTOLKIT_PY_COPIES ${out})
endforeach()
add_custom_target(vtolkit_python_package ALL DEPENDS ${VTOLKIT_PY_COPIES})
add_dependencies(vtolkit_python vtolkit_python_package)

install(TARGETS vtolkit_python LIBRARY DESTINATION ${VTOLKIT_PYTHON_INSTALL_DIR}/vtolkit COMPONENT python)
install(FILES ${VTOLKIT_PY_SOURCES} DESTINATION ${VTOLKIT_PYTHON_INSTALL_DIR}/vtolkit COMPONENT python)

# --- tests: pytest on tests/python, and the examples run as tests so they cannot rot --------------
if(VTOLKIT_BUILD_TESTS)
  set(VTOLKIT_PY_TEST_ENV
    "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}"
    "PYTHONDONTWRITEBYTECODE=1"
    "MPLBACKEND=Agg"
    "VTOLKIT_BIN=$<TARGET_FILE:vtolkit>"
    "VTOLKIT_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "VTOLKIT_PYTHON_DIR=${CMAKE_CURRENT_BINARY_DIR}")
  add_test(NAME python_tests
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python_tests PROPERTIES ENVIRONMENT "${VTOLKIT_PY_TEST_ENV}" TIMEOUT 600)

  foreach(example IN ITEMS single_run compare_thrust_laws)
    set(out ${CMAKE_CURRENT_BINARY_DIR}/example-output/${example})
    add_test(NAME python_example_${example}
      COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/${example}.py --out ${out}
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python_example_${example} PROPERTIES
      ENVIRONMENT "${VTOLKIT_PY_TEST_ENV}" TIMEOUT 300)
  endforeach()
endif()
