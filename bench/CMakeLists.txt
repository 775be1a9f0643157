add_executable(bench_step bench_step.cpp allocation_counter.cpp)
target_link_libraries(bench_step PRIVATE dunes_core benchmark::benchmark PkgConfig::FFTW3)
target_compile_options(bench_step PRIVATE ${DUNES_WARNINGS})
