cmake_minimum_required(VERSION 3.21)

# The version has one source: pyproject.toml.
file(READ "${CMAKE_CURRENT_SOURCE_DIR}/pyproject.toml" _gw_pyproject)
string(REGEX MATCH "\nversion = \"([0-9]+\\.[0-9]+\\.[0-9]+)\"" _gw_match "${_gw_pyproject}")
project(greenwater VERSION ${CMAKE_MATCH_1} LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(NOT DEFINED SKBUILD)
  set(SKBUILD OFF)
endif()
option(GREENWATER_BUILD_PYTHON "Build the Python extension greenwater._core" ${SKBUILD})
option(GREENWATER_BUILD_TESTS "Build the C++ tests (CTest)" OFF)
option(GREENWATER_NATIVE "Optimise for the building machine's CPU (-march=native)" ON)
set(GREENWATER_ENABLE_CUDA "AUTO" CACHE STRING "Build the CUDA backend: ON, OFF or AUTO (when nvcc is found)")
set_property(CACHE GREENWATER_ENABLE_CUDA PROPERTY STRINGS AUTO ON OFF)
set(GREENWATER_CUDA_ARCHITECTURES "90" CACHE STRING "CUDA architectures to compile for (90 = H100/H200)")
set(GREENWATER_ENABLE_EMBREE "AUTO" CACHE STRING "Offer Intel Embree (3 or 4) for 3D closest-point queries: ON, OFF or AUTO (when found)")
set_property(CACHE GREENWATER_ENABLE_EMBREE PROPERTY STRINGS AUTO ON OFF)

include(GNUInstallDirs)
include(cmake/greenwater_dependencies.cmake)

# ---- the C++ library greenwater::core -------------------------------------------------------
add_library(greenwater_core STATIC
  cpp/src/bvh.cpp
  cpp/src/flood_fill.cpp
  cpp/src/geometry.cpp
  cpp/src/memory_bandwidth.cpp
  cpp/src/morton.cpp
  cpp/src/neighbour_search.cpp
  cpp/src/operators.cpp
  cpp/src/parallel.cpp
  cpp/src/poisson.cpp
  cpp/src/weighting.cpp
  cpp/src/solver/advection.cpp
  cpp/src/solver/bodies.cpp
  cpp/src/solver/boundary_points.cpp
  cpp/src/solver/checkpoint.cpp
  cpp/src/solver/cleanup.cpp
  cpp/src/solver/fluid_solver.cpp
  cpp/src/solver/free_surface.cpp
  cpp/src/solver/inflow.cpp
  cpp/src/solver/momentum.cpp
  cpp/src/solver/momentum_source.cpp
  cpp/src/solver/neighbours.cpp
  cpp/src/solver/point_order.cpp
  cpp/src/solver/position_based_dynamics.cpp
  cpp/src/solver/pressure_boundary.cpp
  cpp/src/solver/pressure_equation.cpp
  cpp/src/solver/pressure_solve.cpp
  cpp/src/solver/pressure_sources.cpp
  cpp/src/solver/relaxation.cpp
  cpp/src/solver/sampling.cpp
  cpp/src/solver/settling.cpp
  cpp/src/solver/time_step.cpp
  cpp/src/solver/viscous_term.cpp
  cpp/src/solver/volume_conservation.cpp
  cpp/src/waves/wave_field.cpp)
add_library(greenwater::core ALIAS greenwater_core)
set_target_properties(greenwater_core PROPERTIES OUTPUT_NAME greenwater EXPORT_NAME core POSITION_INDEPENDENT_CODE ON)
target_include_directories(greenwater_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/cpp/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(greenwater_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
target_compile_features(greenwater_core PUBLIC cxx_std_17)
target_compile_options(greenwater_core PRIVATE $<$<AND:$<COMPILE_LANGUAGE:CXX>,$<CXX_COMPILER_ID:GNU,Clang>>:-Wall -Wextra>)
if(GREENWATER_NATIVE AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(greenwater_core PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-march=native>)
endif()

# ---- Embree point queries (optional): another engine for closest_points, chosen at run time ----
if(GREENWATER_WITH_EMBREE)
  target_sources(greenwater_core PRIVATE cpp/src/embree_scene.cpp)
  target_compile_definitions(greenwater_core PUBLIC GREENWATER_HAVE_EMBREE
    PRIVATE GREENWATER_EMBREE_VERSION=${GREENWATER_EMBREE_VERSION})
  target_link_libraries(greenwater_core PRIVATE embree)
endif()

# ---- the CUDA backend (optional): the same kernels, compiled by nvcc into the same library ----
if(GREENWATER_WITH_CUDA)
  # operators_cuda.cu: the operators on CUDA; fluid_solver_cuda.cu: the flow solver's whole step
  # instantiated for backend::Cuda (compiled, not yet run: docs/decisions/015-cuda-step-instantiation.md)
  target_sources(greenwater_core PRIVATE cpp/cuda/operators_cuda.cu cpp/cuda/fluid_solver_cuda.cu)
  set_target_properties(greenwater_core PROPERTIES
    CUDA_ARCHITECTURES "${GREENWATER_CUDA_ARCHITECTURES}" CUDA_STANDARD 17 CUDA_STANDARD_REQUIRED ON)
  target_include_directories(greenwater_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cpp/cuda)
  target_compile_definitions(greenwater_core PUBLIC GREENWATER_HAVE_CUDA)
  target_compile_options(greenwater_core PRIVATE
    $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr --extended-lambda -diag-suppress=20012,20014,20015 -Xcompiler=-fopenmp>)
  target_link_libraries(greenwater_core PUBLIC CUDA::cudart_static)
endif()

# ---- Python extension ---------------------------------------------------------------------------
if(GREENWATER_BUILD_PYTHON)
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  pybind11_add_module(_core MODULE cpp/bindings/module.cpp cpp/bindings/operators_bindings.cpp cpp/bindings/poisson_bindings.cpp cpp/bindings/settings_bindings.cpp cpp/bindings/solver_bindings.cpp cpp/bindings/body_bindings.cpp cpp/bindings/waves_bindings.cpp)
  target_link_libraries(_core PRIVATE greenwater::core)
  target_compile_definitions(_core PRIVATE GREENWATER_VERSION="${PROJECT_VERSION}")
  install(TARGETS _core LIBRARY DESTINATION greenwater)
endif()

# ---- C++ tests ----------------------------------------------------------------------------------
if(GREENWATER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
endif()

# ---- install and export (for find_package(greenwater) from other C++ codes) ---------------------
# The component greenwater_cpp. Inside `pip install .` (SKBUILD) it is left out of the wheel
# (EXCLUDE_FROM_ALL); `cmake --install <build dir> --component greenwater_cpp --prefix <dir>`
# installs it from the same build (scripts/test.sh does, for the find_package consumer test).
set(_gw_cpp_install COMPONENT greenwater_cpp)
if(SKBUILD)
  list(APPEND _gw_cpp_install EXCLUDE_FROM_ALL)
endif()
include(CMakePackageConfigHelpers)
install(TARGETS greenwater_core EXPORT greenwaterTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} ${_gw_cpp_install}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ${_gw_cpp_install})
install(DIRECTORY cpp/include/greenwater DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} ${_gw_cpp_install})
install(EXPORT greenwaterTargets NAMESPACE greenwater:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/greenwater
  ${_gw_cpp_install})
set(GREENWATER_CONFIG_WITH_CUDA ${GREENWATER_WITH_CUDA})
set(GREENWATER_CONFIG_WITH_EMBREE ${GREENWATER_WITH_EMBREE})
set(GREENWATER_CONFIG_EMBREE_VERSION ${GREENWATER_EMBREE_VERSION})
configure_package_config_file(cmake/greenwaterConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/greenwaterConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/greenwater)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/greenwaterConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/greenwaterConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/greenwaterConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/greenwater ${_gw_cpp_install})
