# vkinterp_compile_shaders(<target> SOURCES <file.comp>... [INCLUDE_DIR <dir>]
#                          [SUFFIX <suffix> DEFINES <NAME=value>...])
#
# Compiles each GLSL compute shader with glslangValidator into a C header under
# ${CMAKE_CURRENT_BINARY_DIR}/shaders/<name><suffix>.spv.h holding
# `const uint32_t vkinterp_spv_<name><suffix>[]`; DEFINES are passed as -D<NAME=value>, so one
# source compiles into several variants,
# with a depfile so that editing an included shaders/common/*.glsl file rebuilds the shader.
# The headers are added to <target>'s private include path; generated files never touch the
# source tree.
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)

function(vkinterp_compile_shaders target)
  cmake_parse_arguments(arg "" "INCLUDE_DIR;SUFFIX" "SOURCES;DEFINES" ${ARGN})
  set(defines "")
  foreach(d IN LISTS arg_DEFINES)
    list(APPEND defines "-D${d}")
  endforeach()
  set(out_dir "${CMAKE_CURRENT_BINARY_DIR}/shaders")
  file(MAKE_DIRECTORY "${out_dir}")
  set(headers "")
  foreach(src IN LISTS arg_SOURCES)
    get_filename_component(name "${src}" NAME_WE)
    set(name "${name}${arg_SUFFIX}")
    get_filename_component(abs "${src}" ABSOLUTE)
    set(header "${out_dir}/${name}.spv.h")
    add_custom_command(
      OUTPUT "${header}"
      COMMAND "${GLSLANG_VALIDATOR}" --target-env vulkan1.1 -I${arg_INCLUDE_DIR} ${defines}
              --vn "vkinterp_spv_${name}" --depfile "${header}.d" -o "${header}" "${abs}"
      DEPENDS "${abs}"
      DEPFILE "${header}.d"
      COMMENT "glslang: ${name}"
      VERBATIM)
    list(APPEND headers "${header}")
  endforeach()
  add_custom_target(${target}_shaders${arg_SUFFIX} DEPENDS ${headers})
  add_dependencies(${target} ${target}_shaders${arg_SUFFIX})
  target_include_directories(${target} PRIVATE "${out_dir}")
endfunction()
