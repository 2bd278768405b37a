# pyhhpso._core: the pybind11 module over the hhpso library.
# Every bindings/*.cpp is part of it (one file per header group, see module.cpp).
find_package(Python 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.12 CONFIG QUIET)
if(NOT pybind11_FOUND)
  # A plain CMake build (not scikit-build-core): ask the interpreter where pybind11 lives.
  execute_process(COMMAND "${Python_EXECUTABLE}" -m pybind11 --cmakedir
                  OUTPUT_VARIABLE _pybind11_dir OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE _pybind11_rc)
  if(_pybind11_rc EQUAL 0)
    find_package(pybind11 2.12 CONFIG REQUIRED HINTS "${_pybind11_dir}")
  else()
    message(FATAL_ERROR "pybind11 >= 2.12 not found: pip install 'pybind11>=2.12'")
  endif()
endif()

file(GLOB HHPSO_BINDING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pybind11_add_module(_core MODULE ${HHPSO_BINDING_SOURCES})
target_link_libraries(_core PRIVATE hhpso::hhpso)
if(TARGET hhpso::lcm)
  target_link_libraries(_core PRIVATE hhpso::lcm)
  target_compile_definitions(_core PRIVATE HHPSO_PY_WITH_LCM)
endif()
if(TARGET hhpso::sim)
  target_link_libraries(_core PRIVATE hhpso::sim)
  target_compile_definitions(_core PRIVATE HHPSO_PY_WITH_SIM)
endif()
target_compile_options(_core PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wno-deprecated-copy>)

# Only this lands in the wheel (pyproject.toml: install.components = ["python"]); the
# headers, static library and CMake package of the top level stay out of site-packages.
install(TARGETS _core LIBRARY DESTINATION pyhhpso COMPONENT python)
# The built-in vehicle profiles as files too (pyhhpso.trajectory.VEHICLES_DIR), for users who
# start their own profile from one; the library has them compiled in.
install(FILES ${HHPSO_VEHICLE_PROFILES} DESTINATION pyhhpso/data/vehicles COMPONENT python)
