# hhpso::sim: a quadrotor flying a Trajectory in an ODE world (double precision) over the
# scenario's terrain among its no-fly zones, tracked by a geometric SE(3) controller or the
# Crazyflie firmware's Mellinger controller (controller.hpp).
# Included by the top level when HHPSO_WITH_SIM is ON and ODE is found. ODE has no CMake
# config: it is found with pkg-config (module `ode`).
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(ODE QUIET IMPORTED_TARGET ode)
endif()
if(NOT ODE_FOUND)
  message(WARNING "HHPSO_WITH_SIM is ON but ODE was not found with pkg-config (module 'ode'). "
                  "Building without hhpso::sim. Install it (Debian: apt-get install libode-dev) "
                  "or configure with -DHHPSO_WITH_SIM=OFF to silence this.")
  return()
endif()
message(STATUS "hhpso::sim with ODE ${ODE_VERSION}")

file(GLOB HHPSO_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(hhpso_sim ${HHPSO_SIM_SOURCES})
add_library(hhpso::sim ALIAS hhpso_sim)
set_target_properties(hhpso_sim PROPERTIES EXPORT_NAME sim POSITION_INDEPENDENT_CODE ON
                                           VERSION ${PROJECT_VERSION})
target_include_directories(hhpso_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# ODE is an implementation detail (no public header includes it); a static libhhpso_sim
# still needs libode at link time. Its headers default to double precision (dDOUBLE), and
# the constructor checks that the library agrees.
target_include_directories(hhpso_sim SYSTEM PRIVATE ${ODE_INCLUDE_DIRS})
target_compile_definitions(hhpso_sim PRIVATE dDOUBLE)
target_link_libraries(hhpso_sim PUBLIC hhpso ${ODE_LINK_LIBRARIES}
                                PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
target_compile_options(hhpso_sim PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wno-deprecated-copy>)

install(TARGETS hhpso_sim EXPORT hhpso-sim-targets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/hhpso DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT hhpso-sim-targets NAMESPACE hhpso:: FILE hhpso-sim-targets.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hhpso)
