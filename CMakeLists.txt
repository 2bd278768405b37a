cmake_minimum_required(VERSION 3.16)
project(hhpso VERSION 0.1.0 LANGUAGES CXX)

option(HHPSO_BUILD_TESTS "Build the GoogleTest suite (ctest)" OFF)
option(HHPSO_BUILD_PYTHON "Build the pybind11 module pyhhpso._core" OFF)
option(HHPSO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HHPSO_BUILD_BENCHMARKS "Build the benchmarks in benchmarks/ (bench_fitness, ...)" OFF)
option(HHPSO_WITH_LCM "Build hhpso::lcm (lcm/): trajectory messages, publishing, LCM logs" ON)
option(HHPSO_WITH_SIM "Build hhpso::sim (sim/): an ODE-simulated quadrotor flying trajectories" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fcl REQUIRED)
find_package(nlohmann_json 3.2 REQUIRED)
find_package(Threads REQUIRED)

if(HHPSO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# The library: every cpp/src/*.cpp and cpp/src/optimizers/*.cpp is part of it (one concept a file).
file(GLOB HHPSO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/*.cpp
                                         ${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/optimizers/*.cpp)
# The built-in vehicle profiles (data/vehicles/*.json, neutral data that neither language owns)
# compiled in, so C++ and Python read the same files; they are also installed beside the
# package (share/hhpso/vehicles) and into the Python package (pyhhpso/data/vehicles).
file(GLOB HHPSO_VEHICLE_PROFILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/data/vehicles/*.json)
set(HHPSO_VEHICLE_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/generated/vehicle_profiles_builtin.cpp)
add_custom_command(OUTPUT ${HHPSO_VEHICLE_SOURCE}
  COMMAND ${CMAKE_COMMAND} -DDATA_DIR=${CMAKE_CURRENT_SOURCE_DIR}/data/vehicles
          -DOUTPUT=${HHPSO_VEHICLE_SOURCE} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_vehicle_profiles.cmake
  DEPENDS ${HHPSO_VEHICLE_PROFILES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_vehicle_profiles.cmake
  COMMENT "Embedding the built-in vehicle profiles")
add_library(hhpso ${HHPSO_SOURCES} ${HHPSO_VEHICLE_SOURCE})
add_library(hhpso::hhpso ALIAS hhpso)
set_target_properties(hhpso PROPERTIES POSITION_INDEPENDENT_CODE ON
                                       VERSION ${PROJECT_VERSION})
# hhpso/version.hpp: HHPSO_VERSION_MAJOR/MINOR/PATCH and HHPSO_VERSION_STRING from the
# project version above, generated into the build tree and installed with the other headers.
configure_file(cmake/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/include/hhpso/version.hpp @ONLY)
target_include_directories(hhpso PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/cpp/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(hhpso PUBLIC cxx_std_17)
# FCL and nlohmann-json are implementation details (no public header includes them),
# but a static libhhpso still needs fcl at link time, hence PUBLIC for fcl; nlohmann-json
# is header-only and stays out of the exported interface.
target_link_libraries(hhpso PUBLIC Eigen3::Eigen fcl Threads::Threads
                            PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
target_compile_options(hhpso PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wno-deprecated-copy>)
# The hot path's loops vectorize only without errno from sqrt and without treating a
# division as a possible trap (-fno-math-errno -fno-trapping-math: no result changes), and
# the batch evaluation equals the single one to the last bit only if neither contracts
# a*b+c into an FMA on its own (-ffp-contract=off; also keeps -march builds exact).
target_compile_options(hhpso PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno -fno-trapping-math -ffp-contract=off>)
# The batch kernel is also built for AVX2 and chosen at run time (hhpso/isa.hpp); both give
# the same numbers to the last bit. Off: the baseline kernel only.
option(HHPSO_ISA_DISPATCH "Build the batch kernel for AVX2 too (x86-64, GCC/Clang)" ON)
if(HHPSO_ISA_DISPATCH AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$"
   AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_definitions(hhpso PRIVATE HHPSO_X86_DISPATCH)
endif()

install(TARGETS hhpso EXPORT hhpso-targets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY cpp/include/hhpso DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/include/hhpso/version.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hhpso)
install(FILES ${HHPSO_VEHICLE_PROFILES} DESTINATION ${CMAKE_INSTALL_DATADIR}/hhpso/vehicles)
install(EXPORT hhpso-targets NAMESPACE hhpso:: FILE hhpso-targets.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hhpso)
configure_package_config_file(cmake/hhpsoConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/hhpsoConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hhpso)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/hhpsoConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hhpsoConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/hhpsoConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hhpso)

# Optional components, each in its own folder and target (the core's glob never sees them).
if(HHPSO_WITH_LCM)
  add_subdirectory(lcm)
endif()
if(HHPSO_WITH_SIM)
  add_subdirectory(sim)
endif()

if(HHPSO_BUILD_PYTHON)
  add_subdirectory(bindings)
endif()

if(HHPSO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
endif()

if(HHPSO_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
