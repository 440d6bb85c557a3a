
# bench_extract: hex extraction and quality report on the *_q integer-grid maps and growing boxes.
add_executable(bench_extract bench_extract.cpp)
target_link_libraries(bench_extract PRIVATE hexquant::extract hexquant_flags)
target_compile_definitions(bench_extract PRIVATE HEXQUANT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
