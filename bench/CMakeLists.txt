
# igm stage: rounding baseline over the dataset (bench/bench_igm.cpp).
add_executable(bench_igm bench_igm.cpp)
target_link_libraries(bench_igm PRIVATE hexquant::igm hexquant_flags)
target_compile_definitions(bench_igm PRIVATE HEXQUANT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
