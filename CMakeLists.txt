cmake_minimum_required(VERSION 3.18)
project(mocaplabel VERSION 0.1.0 LANGUAGES CXX)

# One static core library, then optional bindings, tests and fuzzers on top of it.
option(MOCAPLABEL_BUILD_PYTHON "Build the pybind11 module mocaplabel._core" ON)
option(MOCAPLABEL_BUILD_TESTS "Build the GoogleTest unit tests" ON)
option(MOCAPLABEL_WERROR "Treat compiler warnings as errors" OFF)
option(MOCAPLABEL_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(MOCAPLABEL_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer (no recovery)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Index checks (mocaplabel/core/checks.hpp, and the standard library's own under
# _GLIBCXX_ASSERTIONS) where bugs are hunted: debug and sanitized builds.
add_compile_definitions($<$<CONFIG:Debug>:MOCAPLABEL_BOUNDS_CHECKS>)
if(MOCAPLABEL_SANITIZE)
  # Every target, the Python module included: a module loaded into an uninstrumented
  # Python needs the ASan runtime preloaded (tools/sanitize.py does that).
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(MOCAPLABEL_BOUNDS_CHECKS _GLIBCXX_ASSERTIONS)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenEXR CONFIG REQUIRED)

set(MOCAPLABEL_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(MOCAPLABEL_WERROR)
  list(APPEND MOCAPLABEL_WARNINGS -Werror)
endif()

# Sources are grouped by concern under native/src; every .cpp there belongs to the core.
file(GLOB_RECURSE MOCAPLABEL_CORE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/native/src/*.cpp)
add_library(mocaplabel_core STATIC ${MOCAPLABEL_CORE_SOURCES})
target_include_directories(mocaplabel_core PUBLIC ${PROJECT_SOURCE_DIR}/native/include
                                           PRIVATE ${PROJECT_SOURCE_DIR}/native/src)
target_link_libraries(mocaplabel_core PUBLIC Eigen3::Eigen PRIVATE OpenEXR::OpenEXR)
target_compile_options(mocaplabel_core PRIVATE ${MOCAPLABEL_WARNINGS})

if(MOCAPLABEL_BUILD_PYTHON)
  # The interpreter comes from the build: scikit-build-core names it (pip install .), a plain
  # CMake run takes -DPython_EXECUTABLE=... and -Dpybind11_DIR=$(python -m pybind11 --cmakedir).
  find_package(Python 3.10 REQUIRED COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG REQUIRED)
  file(GLOB MOCAPLABEL_BINDING_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/native/python/bindings/*.cpp)
  pybind11_add_module(_core ${MOCAPLABEL_BINDING_SOURCES})
  target_link_libraries(_core PRIVATE mocaplabel_core)
  target_compile_options(_core PRIVATE ${MOCAPLABEL_WARNINGS})
  target_compile_definitions(_core PRIVATE MOCAPLABEL_VERSION="${PROJECT_VERSION}")
  # The wheel's package folder is native/python/mocaplabel (pyproject.toml); the module joins it.
  install(TARGETS _core LIBRARY DESTINATION mocaplabel)
  if(NOT SKBUILD)
    # Outside pip, the package is assembled in the build folder, so that
    # PYTHONPATH=<build>/python imports what the wheel would hold.
    set(MOCAPLABEL_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/mocaplabel)
    set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${MOCAPLABEL_PYTHON_DIR})
    add_custom_target(mocaplabel_python_package ALL
      COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/native/python/mocaplabel ${MOCAPLABEL_PYTHON_DIR}
      COMMENT "Copying the mocaplabel Python package")
    add_dependencies(_core mocaplabel_python_package)
  endif()
endif()

if(MOCAPLABEL_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  file(GLOB_RECURSE MOCAPLABEL_TEST_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/cpp/*.cpp)
  add_executable(mocaplabel_tests ${MOCAPLABEL_TEST_SOURCES})
  # native/src too: unit tests may use private helpers (e.g. the C3D number formats).
  target_include_directories(mocaplabel_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/cpp ${PROJECT_SOURCE_DIR}/native/src)
  target_link_libraries(mocaplabel_tests PRIVATE mocaplabel_core GTest::gtest GTest::gtest_main)
  target_compile_definitions(mocaplabel_tests PRIVATE
    MOCAPLABEL_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
    MOCAPLABEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  include(GoogleTest)
  gtest_discover_tests(mocaplabel_tests DISCOVERY_TIMEOUT 60)
endif()

if(MOCAPLABEL_FUZZ)
  # The readers under test live in the core: instrument it for coverage and sanitizers too.
  # -fno-sanitize-recover: undefined behaviour stops the run like a crash, so the fuzzer reports it.
  target_compile_options(mocaplabel_core PRIVATE -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
  target_compile_definitions(mocaplabel_core PRIVATE MOCAPLABEL_BOUNDS_CHECKS)
  file(GLOB MOCAPLABEL_FUZZ_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/native/fuzz/*.cpp)
  foreach(src ${MOCAPLABEL_FUZZ_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE mocaplabel_core)
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  endforeach()
endif()
