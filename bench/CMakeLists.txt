find_package(benchmark REQUIRED)
add_executable(vkinterp_bench vkinterp_bench.cpp)
target_link_libraries(vkinterp_bench PRIVATE vkinterp::vkinterp vkinterp_internal benchmark::benchmark fmt::fmt
                                             vkinterp_warnings vkinterp_executable)
