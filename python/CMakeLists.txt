# The Python module: python/mawpf/ (the package, pure Python) around the
# extension _mawpf (python/src/, pybind11) that links the whole library.
# Debian's pybind11, numpy and pytest belong to Debian's interpreter: prefer it
# over another python3 earlier on PATH (pyenv, conda) unless one is named.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(WARNING "pybind11 not found (Debian: pybind11-dev python3-dev): the Python module mawpf "
                  "is not built and its tests are not registered")
  return()
endif()

# The extension is a shared object: the library it links must be
# position-independent; hidden visibility keeps calls inside it direct (no
# interposition), so the module runs the same code as fast as the CLI does.
set_target_properties(mawpf_lib PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)

file(GLOB MAWPF_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(_mawpf ${MAWPF_PY_SOURCES})
target_link_libraries(_mawpf PRIVATE mawpf_lib)
target_include_directories(_mawpf PRIVATE ${CMAKE_SOURCE_DIR}/src)
# build/python/ is an importable tree: the package's .py/.pyi files beside the extension.
set(MAWPF_PY_TREE ${CMAKE_BINARY_DIR}/python/mawpf)
set_target_properties(_mawpf PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${MAWPF_PY_TREE})
add_custom_command(TARGET _mawpf POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${CMAKE_CURRENT_SOURCE_DIR}/mawpf ${MAWPF_PY_TREE}
  COMMENT "Python package tree in ${CMAKE_BINARY_DIR}/python")

if(MAWPF_BUILD_TESTS)
  # pytest on python/tests against build/python; exit code 5 (no tests
  # collected) is a failure too: a suite that runs nothing must not pass.
  add_test(NAME python_module
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_module PROPERTIES TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;MAWPF_MAPS=${MAWPF_TEST_MAPS};MAWPF_BINARY=$<TARGET_FILE:mawpf>")
endif()
