# The clothbench Python module (docs/python.md): the extension _clothbench and the pure-Python
# package around it, laid out in the build tree as build/python/clothbench/ (PYTHONPATH=build/python)
# and installed into CB_PYTHON_INSTALL_DIR by cmake --install.
set(CB_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Where cmake --install puts the clothbench package (relative to the prefix)")
set(CB_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/clothbench)

pybind11_add_module(_clothbench MODULE NO_EXTRAS
  src/module.cpp
  src/numpy_mat.cpp
  src/bind_cell.cpp
  src/bind_perception.cpp
  src/bind_policy.cpp
  src/bind_suite.cpp
)
target_link_libraries(_clothbench PRIVATE cb_cell_factory cb_sim_cell cb_flatten_suite cb_dual_arm
                      cb_episode cb_referee cb_perception cb_policies cb_policy_dual_arm)
target_compile_options(_clothbench PRIVATE -Wall -Wextra)
set_target_properties(_clothbench PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CB_PYTHON_PACKAGE_DIR})

# the pure-Python part, copied next to the extension whenever it changes
set(CB_PYTHON_SOURCES __init__.py env.py)
set(CB_PYTHON_COPIES "")
foreach(f ${CB_PYTHON_SOURCES})
  add_custom_command(OUTPUT ${CB_PYTHON_PACKAGE_DIR}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/clothbench/${f}
            ${CB_PYTHON_PACKAGE_DIR}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/clothbench/${f})
  list(APPEND CB_PYTHON_COPIES ${CB_PYTHON_PACKAGE_DIR}/${f})
endforeach()
add_custom_target(clothbench_python_files ALL DEPENDS ${CB_PYTHON_COPIES})
add_dependencies(_clothbench clothbench_python_files)

install(TARGETS _clothbench LIBRARY DESTINATION ${CB_PYTHON_INSTALL_DIR}/clothbench)
foreach(f ${CB_PYTHON_SOURCES})
  install(FILES clothbench/${f} DESTINATION ${CB_PYTHON_INSTALL_DIR}/clothbench)
endforeach()

if(CB_BUILD_TESTS)
  # pytest (Debian python3-pytest) on the build tree's package; the C++ parse of the same depth
  # map comes from the clothbench program (CLOTHBENCH_EXE).
  add_test(NAME python_binding
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_binding PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;CLOTHBENCH_EXE=$<TARGET_FILE:clothbench>;CLOTHBENCH_SOURCE_DIR=${CB_SOURCE_ROOT}"
    TIMEOUT 600)
endif()
