
# Motorcycle tracing (src/trace).
add_executable(bench_trace bench_trace.cpp)
target_link_libraries(bench_trace PRIVATE hexquant::trace hexquant_flags)
target_compile_definitions(bench_trace PRIVATE HEXQUANT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
