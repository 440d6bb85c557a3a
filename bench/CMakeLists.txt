# Sanitization (src/seamless): bench_sanitize [--reps N] [--quick].
add_executable(bench_sanitize bench_sanitize.cpp ${PROJECT_SOURCE_DIR}/tests/seamless/synthetic.cpp)
target_include_directories(bench_sanitize PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bench_sanitize PRIVATE hexquant::seamless hexquant_flags)
target_compile_definitions(bench_sanitize PRIVATE
  HEXQUANT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
