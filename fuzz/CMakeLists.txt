# libFuzzer targets (clang): the job parser, the stop parser and the PNG reader, each run for
# VKINTERP_FUZZ_SECONDS as a test from its seed corpus (fuzz/corpus/<target>). New inputs go to
# the build tree, never the source tree; a crash is saved under build/<preset>/fuzz/crashes.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "VKINTERP_BUILD_FUZZ needs clang (libFuzzer): use the 'sanitize' preset")
endif()
set(VKINTERP_FUZZ_SECONDS 60 CACHE STRING "Seconds each fuzz target runs as a test")

file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/crashes)
foreach(target job stops png)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${target} PRIVATE vkinterp::vkinterp vkinterp::jobs vkinterp_internal vkinterp_warnings
                                               vkinterp_executable)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/corpus/${target})
  set(dict)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${target}.dict)
    set(dict -dict=${CMAKE_CURRENT_SOURCE_DIR}/${target}.dict)
  endif()
  add_test(NAME fuzz.${target}
           COMMAND fuzz_${target} -max_total_time=${VKINTERP_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
                   -print_final_stats=1 -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/crashes/${target}-
                   ${dict} ${CMAKE_CURRENT_BINARY_DIR}/corpus/${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  set_tests_properties(fuzz.${target} PROPERTIES LABELS fuzz TIMEOUT 600)
endforeach()
target_link_libraries(fuzz_png PRIVATE vkinterp_raster)
