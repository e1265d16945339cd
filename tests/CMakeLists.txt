find_package(GTest REQUIRED)
include(GoogleTest)

add_library(vkinterp_test_support INTERFACE)
target_include_directories(vkinterp_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vkinterp_test_support INTERFACE vkinterp::vkinterp vkinterp::jobs vkinterp_internal GTest::gtest
                                                     GTest::gtest_main vkinterp_executable)

# The tests' own code is compiled for build time, the library for speed: under RelWithDebInfo
# the test sources take -O1 and line tables (-g1), which cuts a fifth of the default build; the
# library and the tool they test keep the configuration's -O2 -g. (The sanitize preset keeps
# its -O1 for the tests too: at -O0 their double references make the suite twice as slow.)
add_library(vkinterp_test_flags INTERFACE)
target_compile_options(vkinterp_test_flags INTERFACE "$<$<CONFIG:RelWithDebInfo>:-O1;-g1>")

# Each test executable compiles its sources in a few unity batches: GoogleTest's, GLM's and
# fmt's templates are then instantiated once a batch instead of once a file. The sources keep to
# their own names for it (two that replace the same Vulkan entry point compile alone).
function(vkinterp_unity_tests target batch)
  set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${batch})
endfunction()

# CPU reference, job file, .npy and chunking: no Vulkan device needed.
add_executable(vkinterp_cpu_tests
  cpu/cardinal_test.cpp
  cpu/colour_test.cpp
  cpu/css_examples_test.cpp
  cpu/hermite_test.cpp
  cpu/families_test.cpp
  cpu/frames_test.cpp
  cpu/natural_blocks_test.cpp
  cpu/sampling_test.cpp
  cpu/series_test.cpp
  cpu/surface_test.cpp
  core/agreement_test.cpp
  core/chunking_test.cpp
  core/job_file_test.cpp
  core/npy_test.cpp
  core/replan_test.cpp
  core/values_test.cpp)
target_link_libraries(vkinterp_cpu_tests PRIVATE vkinterp_test_support vkinterp_test_flags vkinterp_warnings)
vkinterp_unity_tests(vkinterp_cpu_tests 6)
gtest_discover_tests(vkinterp_cpu_tests TEST_PREFIX "cpu." DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES)

# The Vulkan engine on the default device (lavapipe here), validation layer on.
add_executable(vkinterp_gpu_tests
  gpu/cardinal_conformance_test.cpp
  gpu/hermite_conformance_test.cpp
  gpu/engine_test.cpp
  gpu/families_conformance_test.cpp
  gpu/colour_conformance_test.cpp
  gpu/fault_injection_test.cpp
  gpu/edge_numbers_test.cpp
  gpu/soak_test.cpp
  gpu/embedding_test.cpp
  gpu/pipeline_cache_test.cpp
  gpu/packed_rows_test.cpp
  gpu/surface_conformance_test.cpp
  gpu/frames_conformance_test.cpp
  gpu/series_conformance_test.cpp)
target_link_libraries(vkinterp_gpu_tests PRIVATE vkinterp::vkinterp vkinterp_internal GTest::gtest GTest::gtest_main
                                                 vkinterp_test_flags vkinterp_warnings vkinterp_executable)
# The engine tests reach into the context's internals.
target_include_directories(vkinterp_gpu_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
vkinterp_unity_tests(vkinterp_gpu_tests 4)
set_source_files_properties(gpu/soak_test.cpp gpu/pipeline_cache_test.cpp ${PROJECT_SOURCE_DIR}/tests/support/keep_loaded_modules.cpp
                            PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
gtest_discover_tests(vkinterp_gpu_tests TEST_PREFIX "gpu." DISCOVERY_TIMEOUT 60)

# The command-line tool, run as a user runs it.
if(TARGET vkinterp_cli)
  add_executable(vkinterp_cli_tests cli/cli_test.cpp cli/colour_cli_test.cpp cli/option_errors_test.cpp)
  target_link_libraries(vkinterp_cli_tests PRIVATE vkinterp_test_support vkinterp_raster nlohmann_json::nlohmann_json
                                                   vkinterp_test_flags vkinterp_warnings)
  target_compile_definitions(vkinterp_cli_tests PRIVATE VKINTERP_CLI="$<TARGET_FILE:vkinterp_cli>"
                                                     VKINTERP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(vkinterp_cli_tests vkinterp_cli)
  vkinterp_unity_tests(vkinterp_cli_tests 2)
  gtest_discover_tests(vkinterp_cli_tests TEST_PREFIX "cli." DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES)

  # PNG reading and writing, text drawing and the progress line, without running the tool.
  add_executable(vkinterp_raster_tests cli/raster_test.cpp cli/progress_test.cpp)
  target_link_libraries(vkinterp_raster_tests PRIVATE vkinterp_raster vkinterp_test_support vkinterp_test_flags
                                                    vkinterp_warnings)
  vkinterp_unity_tests(vkinterp_raster_tests 2)
  gtest_discover_tests(vkinterp_raster_tests TEST_PREFIX "cli." DISCOVERY_TIMEOUT 60)
endif()

# What LeakSanitizer reports (docs/RELIABILITY.md). A module that keeps a block in a global and
# is unloaded by a shared library (as the Vulkan loader unloads the driver) is reported as a leak
# of "<unknown module>" without the kept modules, and not with them; a block a kept module loses
# is still reported, by its function; a run on the device is clean; a leak in vkinterp's own
# code is reported, through cmake/lsan.supp, naming the function that allocated it.
if(VKINTERP_KEEP_LOADED_MODULES)
  add_library(vkinterp_driver_like_module MODULE sanitizer/driver_like_module.cpp)
  target_compile_options(vkinterp_driver_like_module PRIVATE -fno-sanitize=all)  # as a driver is built
  add_library(vkinterp_module_loader SHARED sanitizer/module_loader.cpp)
  target_link_libraries(vkinterp_module_loader PRIVATE ${CMAKE_DL_LIBS})
  foreach(probe leak_probe leak_probe_unkept)
    add_executable(${probe} sanitizer/leak_probe.cpp)
    target_include_directories(${probe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${probe} PRIVATE vkinterp::vkinterp vkinterp_internal vkinterp_module_loader vkinterp_warnings)
    add_dependencies(${probe} vkinterp_driver_like_module)
  endforeach()
  target_link_libraries(leak_probe PRIVATE vkinterp_executable)
  set(check sh ${CMAKE_CURRENT_SOURCE_DIR}/sanitizer/check_leak_report.sh)
  set(module $<TARGET_FILE:vkinterp_driver_like_module>)
  add_test(NAME sanitizer.AnUnloadedModulesBlockIsReportedWithoutKeptModules
           COMMAND ${check} leak "Direct leak of 128 byte" "unknown module" -- $<TARGET_FILE:leak_probe_unkept>
                   module ${module})
  add_test(NAME sanitizer.AnUnloadedModulesBlockIsNotALeakWithKeptModules
           COMMAND ${check} clean -- $<TARGET_FILE:leak_probe> module ${module})
  add_test(NAME sanitizer.ABlockAKeptModuleLosesIsReportedByName
           COMMAND ${check} leak "Direct leak of 64 byte" "in vkinterp_test_lose_block" -- $<TARGET_FILE:leak_probe>
                   module-leak ${module})
  add_test(NAME sanitizer.ARunOnTheDeviceIsClean COMMAND ${check} clean -- $<TARGET_FILE:leak_probe> gpu)
  add_test(NAME sanitizer.ALeakInVkinterpIsReportedByName
           COMMAND ${check} leak "Direct leak of" "in vkinterp::make_cpu_evaluator" -- $<TARGET_FILE:leak_probe> gpu-leak)
  set_tests_properties(sanitizer.AnUnloadedModulesBlockIsReportedWithoutKeptModules
                       sanitizer.AnUnloadedModulesBlockIsNotALeakWithKeptModules
                       sanitizer.ABlockAKeptModuleLosesIsReportedByName sanitizer.ARunOnTheDeviceIsClean
                       sanitizer.ALeakInVkinterpIsReportedByName PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

# The shaders take every binding and constant id from shaders/common/wire.h.
add_test(NAME wire COMMAND sh ${PROJECT_SOURCE_DIR}/cmake/check_wire.sh)

# The families with abscissae against SciPy and numpy (Debian's, which cmake/setup.sh installs):
# seeded batches on uneven x, on the CPU reference and on the device under the validation layer.
# Under the sanitizers on the CPU reference only: the device's paths are the conformance
# suites' there, and lavapipe under ASan would add a minute and a half to CI.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
  set(scipy_devices "")
else()
  set(scipy_devices --gpu)
endif()
add_test(NAME scipy.AbscissaFamiliesAgreeWithScipy
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scipy/scipy_agreement.py $<TARGET_FILE:vkinterp_cli>
                 ${scipy_devices})
set_tests_properties(scipy.AbscissaFamiliesAgreeWithScipy PROPERTIES TIMEOUT 900)

# CSS colours against colorjs.io (from the npm registry, which cmake/setup.sh installs): seeded
# random colours in every syntax and every named colour, as --stops parses them, on the device
# under the validation layer (the CPU reference under the sanitizers, as above).
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
  set(css_device cpu)
else()
  set(css_device auto)
endif()
add_test(NAME css.ColoursAgreeWithColorjs
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/css/colorjs_agreement.py $<TARGET_FILE:vkinterp_cli>
                 --device ${css_device})
set_tests_properties(css.ColoursAgreeWithColorjs PROPERTIES TIMEOUT 300)
# Interpolation in every CSS space and hue mode, none carried forward, premultiplied alpha and the
# CSS gamut mapping, against colorjs.io, on the CPU twin (the device's output equals it bit for
# bit: gpu.ColourGpu.GradientsMatchTheCpuInEveryConfiguration).
add_test(NAME css.InterpolationAgreesWithColorjs
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/css/colorjs_interpolation.py $<TARGET_FILE:vkinterp_cli>
                 --device cpu)
set_tests_properties(css.InterpolationAgreesWithColorjs PROPERTIES TIMEOUT 300)

# Surfaces through the command line: natural and B-spline surfaces against SciPy, the meshes
# against the Khronos glTF-Validator (from the npm registry, which cmake/setup.sh installs) and a
# PLY reader, on the device under the validation layer (the CPU reference under the sanitizers).
add_test(NAME mesh.SurfaceOutputsAgreeWithScipyAndTheGltfValidator
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mesh/mesh_outputs.py $<TARGET_FILE:vkinterp_cli>
                 --device ${css_device})
set_tests_properties(mesh.SurfaceOutputsAgreeWithScipyAndTheGltfValidator PROPERTIES TIMEOUT 300)

# Frames and sweeps through the command line: Frenet frames, curvature and torsion against numpy's
# cubics, rotation-minimizing frames against a numpy-integrated frame, tubes on their circles with
# outward normals, and every profile's mesh through the Khronos glTF-Validator.
add_test(NAME mesh.FramesAndSweepsAgreeWithNumpyAndTheGltfValidator
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mesh/sweep_outputs.py $<TARGET_FILE:vkinterp_cli>
                 --device ${css_device})
set_tests_properties(mesh.FramesAndSweepsAgreeWithNumpyAndTheGltfValidator PROPERTIES TIMEOUT 300)

# The Python module's SciPy-shaped classes against SciPy (pytest), on the CPU reference and on
# the device under the validation layer.
if(VKINTERP_BUILD_PYTHON)
  foreach(device cpu auto)
    add_test(NAME python.ScipyShapedClasses.${device}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(
      python.ScipyShapedClasses.${device}
      PROPERTIES ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;VKINTERP_TEST_DEVICE=${device};VKINTERP_VALIDATION=1"
                 TIMEOUT 600)
  endforeach()
endif()

# Formatting drift fails the suite.
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
  add_test(NAME format COMMAND sh ${PROJECT_SOURCE_DIR}/cmake/check_format.sh)
endif()

# The installed package, used by the example application in its own CMake project.
add_test(NAME install.example
         COMMAND sh ${PROJECT_SOURCE_DIR}/cmake/check_example.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/install_example ${CMAKE_CXX_COMPILER} "${CMAKE_CXX_FLAGS}"
                 "${CMAKE_EXE_LINKER_FLAGS}"
                 "$<$<BOOL:${VKINTERP_KEEP_LOADED_MODULES}>:keep-modules>")
set_tests_properties(install.example PROPERTIES TIMEOUT 300)

# bench/kit.sh's portable folder, packed from this build and run with one test and one benchmark.
if(VKINTERP_BUILD_BENCH AND TARGET vkinterp_cli)
  add_test(NAME kit COMMAND sh ${PROJECT_SOURCE_DIR}/cmake/check_kit.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                            ${CMAKE_CURRENT_BINARY_DIR}/kit_check)
  set_tests_properties(kit PROPERTIES TIMEOUT 300)
endif()
