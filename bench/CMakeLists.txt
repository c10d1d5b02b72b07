find_package(benchmark REQUIRED)

add_executable(modalkin_benchmarks bench_kinematics.cpp bench_ik.cpp bench_kinds.cpp bench_batch.cpp bench_dynamics.cpp
                                   bench_sensing.cpp)
target_link_libraries(modalkin_benchmarks PRIVATE modalkin::nlopt modalkin_warnings modalkin_native benchmark::benchmark_main)

add_executable(fig18_spiral_times fig18_spiral_times.cpp)
target_link_libraries(fig18_spiral_times PRIVATE modalkin::modalkin modalkin_warnings modalkin_native)

add_executable(ik_suites ik_suites.cpp)
target_link_libraries(ik_suites PRIVATE modalkin::nlopt modalkin_warnings modalkin_native)
