# Dependencies of greenwater: OpenMP (required), Eigen 3 (required), CUDA and Embree (optional).

find_package(OpenMP REQUIRED COMPONENTS CXX)

# Eigen: a system package (Debian libeigen3-dev) or, inside `pip install .`, the cmeel-eigen
# wheel from the build requirements, which installs to <site-packages>/cmeel.prefix.
find_package(Eigen3 3.3 CONFIG QUIET)
if(NOT Eigen3_FOUND)
  find_package(Python 3.9 COMPONENTS Interpreter)
  if(Python_Interpreter_FOUND)
    execute_process(
      COMMAND ${Python_EXECUTABLE} -c
        "import os, sys; print(next((p for p in (os.path.join(s, 'cmeel.prefix') for s in sys.path) if os.path.isdir(p)), ''))"
      OUTPUT_VARIABLE _gw_cmeel_prefix OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(_gw_cmeel_prefix)
      list(APPEND CMAKE_PREFIX_PATH "${_gw_cmeel_prefix}")
    endif()
  endif()
  find_package(Eigen3 3.3 CONFIG REQUIRED)
endif()
message(STATUS "greenwater: Eigen ${Eigen3_VERSION} from ${Eigen3_DIR}")

set(GREENWATER_WITH_CUDA OFF)
if(GREENWATER_ENABLE_CUDA STREQUAL "AUTO" OR GREENWATER_ENABLE_CUDA)
  include(CheckLanguage)
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    enable_language(CUDA)
    find_package(CUDAToolkit REQUIRED)
    set(GREENWATER_WITH_CUDA ON)
  elseif(NOT GREENWATER_ENABLE_CUDA STREQUAL "AUTO")
    message(FATAL_ERROR "GREENWATER_ENABLE_CUDA=ON but no CUDA compiler was found (set CMAKE_CUDA_COMPILER)")
  endif()
endif()
message(STATUS "greenwater: CUDA backend ${GREENWATER_WITH_CUDA}")

# Embree: Debian's libembree-dev (Embree 3) or an Embree 4 install; 3D closest points only.
set(GREENWATER_WITH_EMBREE OFF)
set(GREENWATER_EMBREE_VERSION "")
if(GREENWATER_ENABLE_EMBREE STREQUAL "AUTO" OR GREENWATER_ENABLE_EMBREE)
  find_package(embree 4 CONFIG QUIET)
  if(NOT embree_FOUND)
    find_package(embree 3 CONFIG QUIET)
  endif()
  if(embree_FOUND)
    set(GREENWATER_WITH_EMBREE ON)
    set(GREENWATER_EMBREE_VERSION ${embree_VERSION_MAJOR})
  elseif(NOT GREENWATER_ENABLE_EMBREE STREQUAL "AUTO")
    message(FATAL_ERROR "GREENWATER_ENABLE_EMBREE=ON but Embree 3 or 4 was not found (Debian: apt-get install libembree-dev; or set embree_DIR)")
  endif()
endif()
if(GREENWATER_WITH_EMBREE)
  message(STATUS "greenwater: Embree ${embree_VERSION} from ${embree_DIR}")
else()
  message(STATUS "greenwater: Embree OFF")
endif()
