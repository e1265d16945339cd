cmake_minimum_required(VERSION 3.25)
project(vkinterp VERSION 0.1.0 DESCRIPTION "Batch spline and colour interpolation in Vulkan compute"
        LANGUAGES CXX)

option(VKINTERP_BUILD_CLI "Build the vkinterp command-line tool" ${PROJECT_IS_TOP_LEVEL})
option(VKINTERP_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(VKINTERP_BUILD_BENCH "Build the Google Benchmark program" ${PROJECT_IS_TOP_LEVEL})
option(VKINTERP_BUILD_FUZZ "Build the libFuzzer targets and run them as tests (clang)" OFF)
# The Python module (python/, docs/PYTHON.md): pybind11 from Debian's packages. Not under the
# sanitizers (a Python extension would need their runtimes preloaded into the interpreter).
set(vkinterp_python_default OFF)
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
  set(vkinterp_python_default ON)
endif()
option(VKINTERP_BUILD_PYTHON "Build the Python module vkinterp" ${vkinterp_python_default})
# On by default where the flags ask for LeakSanitizer (AddressSanitizer includes it).
set(vkinterp_leak_sanitizer OFF)
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=([^ ]*,)?(address|leak)(,| |$)")
  set(vkinterp_leak_sanitizer ON)
endif()
option(VKINTERP_KEEP_LOADED_MODULES
       "Link a dlclose() that keeps modules loaded into every executable (LeakSanitizer builds)"
       ${vkinterp_leak_sanitizer})

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(Shaders)

find_package(Vulkan 1.2 REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(fmt 9 REQUIRED)

# Warnings live on a private interface target, never on globals.
add_library(vkinterp_warnings INTERFACE)
target_compile_options(vkinterp_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                   -Wno-sign-conversion
                                                   -Wno-missing-field-initializers)

# Linked into every executable this project builds. Under LeakSanitizer (the sanitize and debug
# presets) it carries a dlclose() that keeps the Vulkan driver and layers loaded after
# vkDestroyInstance, so that the blocks they hold in their globals are not reported as leaks of
# "<unknown module>" (tests/support/keep_loaded_modules.cpp). Empty otherwise.
add_library(vkinterp_executable INTERFACE)
if(VKINTERP_KEEP_LOADED_MODULES)
  target_sources(vkinterp_executable INTERFACE ${PROJECT_SOURCE_DIR}/tests/support/keep_loaded_modules.cpp)
  target_link_options(vkinterp_executable INTERFACE -Wl,--export-dynamic-symbol=dlclose)
endif()

# The CPU twins must round exactly like the shaders: no FMA contraction (docs/MATH.md section 8).
add_library(vkinterp_fp INTERFACE)
target_compile_options(vkinterp_fp INTERFACE -ffp-contract=off)

# The shaders and their CPU twins, from the table of src/core/kernels.def (one entry a shader).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/core/kernels.def)
foreach(kind CURVE IMAGE)
  file(STRINGS ${PROJECT_SOURCE_DIR}/src/core/kernels.def lines REGEX "^VKINTERP_${kind}_SHADER\\(")
  set(vkinterp_${kind}_shaders "")
  foreach(line IN LISTS lines)
    string(REGEX REPLACE "^VKINTERP_${kind}_SHADER\\(([a-z0-9_]+)\\).*" "\\1" name "${line}")
    list(APPEND vkinterp_${kind}_shaders ${name})
  endforeach()
endforeach()
set(vkinterp_shader_sources "")
set(vkinterp_twin_sources "")
foreach(name IN LISTS vkinterp_CURVE_shaders vkinterp_IMAGE_shaders)
  list(APPEND vkinterp_shader_sources shaders/${name}.comp)
  list(APPEND vkinterp_twin_sources src/cpu/${name}.cpp)
endforeach()
list(TRANSFORM vkinterp_CURVE_shaders PREPEND shaders/ OUTPUT_VARIABLE vkinterp_curve_shader_sources)
list(TRANSFORM vkinterp_curve_shader_sources APPEND .comp)

add_library(vkinterp
  src/colour/analysis.cpp
  src/colour/colour.cpp
  src/colour/css_colour.cpp
  src/colour/css_gradient.cpp
  src/colour/image_engine.cpp
  src/colour/spaces.cpp
  src/colour/stop_table.cpp
  src/core/abscissae.cpp
  src/core/agreement.cpp
  src/core/arc_length.cpp
  src/core/error.cpp
  src/core/curve.cpp
  src/core/batch.cpp
  src/core/chunking.cpp
  src/core/evaluator.cpp
  src/core/frames.cpp
  src/core/natural_blocks.cpp
  src/core/replace_file.cpp
  src/core/replan.cpp
  src/core/series.cpp
  ${vkinterp_twin_sources}
  src/cpu/cpu_evaluator.cpp
  src/gpu/vk_dispatch.cpp
  src/gpu/context.cpp
  src/gpu/devices.cpp
  src/gpu/shaders.cpp
  src/gpu/gpu_evaluator.cpp
  src/gpu/curve_dispatch.cpp
  src/gpu/streaming.cpp
  src/gpu/direct_output.cpp
  src/gpu/natural_solve.cpp
  src/gpu/submitted_jobs.cpp
  src/gpu/record_mode.cpp
  src/gpu/output_path.cpp
  src/gpu/jobs.cpp
  src/gpu/pipeline_cache.cpp
  src/gpu/gpu_image_engine.cpp
  src/gpu/gpu_surface_engine.cpp
  src/gpu/series_runner.cpp
  src/surface/surface.cpp
  src/gpu/resources.cpp)
add_library(vkinterp::vkinterp ALIAS vkinterp)
# What the library's own sources, and the tests and tools that reach into them, compile with:
# the private headers under src/ and GLM's configuration. An application gets neither: the
# public headers use GLM's types only as data.
add_library(vkinterp_internal INTERFACE)
target_include_directories(vkinterp_internal INTERFACE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(vkinterp_internal INTERFACE GLM_FORCE_CXX17 GLM_FORCE_SIZE_T_LENGTH)
target_include_directories(vkinterp
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(vkinterp
  PUBLIC Vulkan::Vulkan glm::glm
  PRIVATE fmt::fmt $<BUILD_INTERFACE:vkinterp_internal> $<BUILD_INTERFACE:vkinterp_warnings>
          $<BUILD_INTERFACE:vkinterp_fp>)
vkinterp_compile_shaders(vkinterp INCLUDE_DIR "${PROJECT_SOURCE_DIR}/shaders" SOURCES ${vkinterp_shader_sources})
# The curve kernels and the surface kernel again, writing their results through storage buffers
# instead of storage texel buffers (shaders/common/chunk.glsl); the engine measures which is
# fastest per device.
vkinterp_compile_shaders(vkinterp
  INCLUDE_DIR "${PROJECT_SOURCE_DIR}/shaders"
  SUFFIX _storage DEFINES VKINTERP_STORAGE_OUTPUT=1
  SOURCES ${vkinterp_curve_shader_sources} shaders/surface.comp)
# And writing each row as two 64-bit words.
vkinterp_compile_shaders(vkinterp
  INCLUDE_DIR "${PROJECT_SOURCE_DIR}/shaders"
  SUFFIX _storage64 DEFINES VKINTERP_STORAGE_OUTPUT=1 VKINTERP_STORE_64=1
  SOURCES ${vkinterp_curve_shader_sources} shaders/surface.comp)

# The tool layer: job files and .npy arrays (vkinterp/job_file.hpp, vkinterp/npy.hpp), so that
# the embeddable library needs no JSON library.
add_library(vkinterp_jobs src/core/job_file.cpp src/core/npy.cpp)
add_library(vkinterp::jobs ALIAS vkinterp_jobs)
set_target_properties(vkinterp_jobs PROPERTIES EXPORT_NAME jobs)
target_link_libraries(vkinterp_jobs
  PUBLIC vkinterp
  PRIVATE nlohmann_json::nlohmann_json fmt::fmt $<BUILD_INTERFACE:vkinterp_internal>
          $<BUILD_INTERFACE:vkinterp_warnings>)

if(VKINTERP_BUILD_CLI)
  find_package(CLI11 REQUIRED)
  find_package(PNG REQUIRED)
  find_package(Freetype REQUIRED)
  # Pictures (PNG files, text drawing, SVG plots), with the atomic output files they are written
  # through.
  add_library(vkinterp_raster STATIC src/cli/raster.cpp src/cli/svg.cpp src/cli/output.cpp src/cli/mesh.cpp)
  target_link_libraries(vkinterp_raster PUBLIC vkinterp::vkinterp vkinterp::jobs vkinterp_internal
                                        PRIVATE fmt::fmt PNG::PNG Freetype::Freetype nlohmann_json::nlohmann_json vkinterp_warnings)
  add_executable(vkinterp_cli
    src/cli/main.cpp
    src/cli/cmd_devices.cpp
    src/cli/cmd_eval.cpp
    src/cli/cmd_surface.cpp
    src/cli/cmd_frames.cpp
    src/cli/cmd_demo.cpp
    src/cli/cmd_colour.cpp
    src/cli/cmd_plot.cpp
    src/cli/cmd_replan.cpp)
  set_target_properties(vkinterp_cli PROPERTIES OUTPUT_NAME vkinterp)
  target_link_libraries(vkinterp_cli PRIVATE vkinterp::vkinterp vkinterp::jobs vkinterp_internal CLI11::CLI11
                                             fmt::fmt nlohmann_json::nlohmann_json vkinterp_warnings)
  target_link_libraries(vkinterp_cli PRIVATE vkinterp_raster vkinterp_executable)
endif()

# The package: headers, the library and vkinterpConfig.cmake (find_package(vkinterp)).
include(CMakePackageConfigHelpers)
install(DIRECTORY include/vkinterp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp"
        PATTERN "*.def")
install(TARGETS vkinterp vkinterp_jobs EXPORT vkinterpTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
set(VKINTERP_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/vkinterp)
install(EXPORT vkinterpTargets NAMESPACE vkinterp:: DESTINATION ${VKINTERP_CMAKE_DIR})
configure_package_config_file(cmake/vkinterpConfig.cmake.in ${PROJECT_BINARY_DIR}/vkinterpConfig.cmake
                              INSTALL_DESTINATION ${VKINTERP_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/vkinterpConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/vkinterpConfig.cmake ${PROJECT_BINARY_DIR}/vkinterpConfigVersion.cmake
        DESTINATION ${VKINTERP_CMAKE_DIR})
if(VKINTERP_BUILD_CLI)
  install(TARGETS vkinterp_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
# For an application's LeakSanitizer builds (docs/RELIABILITY.md).
install(FILES tests/support/keep_loaded_modules.cpp DESTINATION ${CMAKE_INSTALL_DATADIR}/vkinterp)

if(VKINTERP_BUILD_PYTHON)
  # Debian's python3 and its pybind11; the module lands in build/<preset>/python/vkinterp, with
  # the package's Python files, so that PYTHONPATH=build/<preset>/python imports it.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)  # Debian's, whose numpy and SciPy the tests use
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG)
  endif()
  if(NOT Python3_FOUND OR NOT pybind11_FOUND)
    message(WARNING "The Python module is not built: it needs python3-dev and pybind11-dev (cmake/setup.sh installs "
                    "them), or -DVKINTERP_BUILD_PYTHON=OFF")
    set(VKINTERP_BUILD_PYTHON OFF)
  endif()
endif()
if(VKINTERP_BUILD_PYTHON)
  set_target_properties(vkinterp PROPERTIES POSITION_INDEPENDENT_CODE ON)
  pybind11_add_module(vkinterp_python python/module.cpp)
  set_target_properties(vkinterp_python PROPERTIES OUTPUT_NAME _vkinterp LIBRARY_OUTPUT_DIRECTORY
                                                                         $<1:${PROJECT_BINARY_DIR}/python/vkinterp>)
  target_link_libraries(vkinterp_python PRIVATE vkinterp::vkinterp)
  add_custom_command(
    OUTPUT ${PROJECT_BINARY_DIR}/python/vkinterp/__init__.py
    COMMAND ${CMAKE_COMMAND} -E copy ${PROJECT_SOURCE_DIR}/python/vkinterp/__init__.py
            ${PROJECT_BINARY_DIR}/python/vkinterp/__init__.py
    DEPENDS ${PROJECT_SOURCE_DIR}/python/vkinterp/__init__.py)
  add_custom_target(vkinterp_python_files ALL DEPENDS ${PROJECT_BINARY_DIR}/python/vkinterp/__init__.py)
  add_dependencies(vkinterp_python vkinterp_python_files)
  # Where Debian's python3 finds packages under the prefix (/usr/local/lib/python3.11/dist-packages).
  set(VKINTERP_PYTHON_DIR
      ${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages/vkinterp)
  if(CMAKE_INSTALL_LIBDIR MATCHES "^lib/")
    set(VKINTERP_PYTHON_DIR lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages/vkinterp)
  endif()
  install(TARGETS vkinterp_python LIBRARY DESTINATION ${VKINTERP_PYTHON_DIR})
  install(FILES python/vkinterp/__init__.py DESTINATION ${VKINTERP_PYTHON_DIR})
endif()

if(VKINTERP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(VKINTERP_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(VKINTERP_BUILD_FUZZ)
  if(NOT VKINTERP_BUILD_TESTS OR NOT VKINTERP_BUILD_CLI)
    message(FATAL_ERROR "VKINTERP_BUILD_FUZZ needs VKINTERP_BUILD_TESTS and VKINTERP_BUILD_CLI")
  endif()
  add_subdirectory(fuzz)
endif()
