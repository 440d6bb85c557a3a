# Benchmarks print tables (medians, ratios); they never assert timings.
add_executable(bench_foundation bench_foundation.cpp)
target_link_libraries(bench_foundation PRIVATE hexquant::param hexquant::generate hexquant_flags)
target_compile_definitions(bench_foundation PRIVATE
  HEXQUANT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")

# bench_mc: motorcycle complex build + validate per dataset file.
add_executable(bench_mc bench_mc.cpp)
target_link_libraries(bench_mc PRIVATE hexquant::mc hexquant_flags)
target_compile_definitions(bench_mc PRIVATE HEXQUANT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
# bench_extract: hex extraction and quality report on the *_q integer-grid maps and growing boxes.
add_executable(bench_extract bench_extract.cpp ${PROJECT_SOURCE_DIR}/tests/extract/mesh_compare.cpp)
target_include_directories(bench_extract PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bench_extract PRIVATE hexquant::extract TBB::tbb hexquant_flags)
target_compile_definitions(bench_extract PRIVATE HEXQUANT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
# Sanitization (src/seamless): bench_sanitize [--reps N] [--quick] [--walls].
add_executable(bench_sanitize bench_sanitize.cpp ${PROJECT_SOURCE_DIR}/tests/seamless/synthetic.cpp)
target_include_directories(bench_sanitize PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bench_sanitize PRIVATE hexquant::seamless hexquant::mc hexquant::pipeline
  hexquant::generate
  hexquant_flags)
target_compile_definitions(bench_sanitize PRIVATE
  HEXQUANT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
# Motorcycle tracing (src/trace).
add_executable(bench_trace bench_trace.cpp)
target_link_libraries(bench_trace PRIVATE hexquant::trace hexquant_flags)
target_compile_definitions(bench_trace PRIVATE HEXQUANT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")

# bench_quantize: Table 1 (coarsest quantization per value range) and ms per arc.
add_executable(bench_quantize bench_quantize.cpp)
target_link_libraries(bench_quantize PRIVATE hexquant::quantize hexquant::trace hexquant::seamless
  hexquant::generate hexquant_flags)
target_compile_definitions(bench_quantize PRIVATE HEXQUANT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
# igm stage: the stress corpus, the rounding baseline over the dataset, scaling (bench_igm.cpp).
add_executable(bench_igm bench_igm.cpp igm_corpus.cpp)
target_link_libraries(bench_igm PRIVATE hexquant::igm hexquant::blockwise hexquant::quantize hexquant::seamless
  hexquant::trace hexquant::generate hexquant_flags)
target_compile_definitions(bench_igm PRIVATE HEXQUANT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
# bench_pipeline: the whole method, qgp vs rounding per file at one N, and --coarsest (Table 2).
add_executable(bench_pipeline bench_pipeline.cpp)
target_link_libraries(bench_pipeline PRIVATE hexquant::pipeline nlohmann_json::nlohmann_json
  hexquant_flags)
target_compile_definitions(bench_pipeline PRIVATE HEXQUANT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
# bench_requantize: hex-mesh input (paper Sec. 7.2.1, Table 3): base-complex blocks in and out.
add_executable(bench_requantize bench_requantize.cpp)
target_link_libraries(bench_requantize PRIVATE hexquant::pipeline nlohmann_json::nlohmann_json
  hexquant_flags)
target_compile_definitions(bench_requantize PRIVATE
  HEXQUANT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
# bench_optimize: the hex geometry stage on the pipeline's meshes (N = 1000, coarsest, scaling).
add_executable(bench_optimize bench_optimize.cpp)
target_link_libraries(bench_optimize PRIVATE hexquant::pipeline hexquant::optimize
  nlohmann_json::nlohmann_json hexquant_flags)
target_compile_definitions(bench_optimize PRIVATE HEXQUANT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
# bench_blockwise: blockwise vs global integer-grid map at s = 0 (dataset + stress corpus).
add_executable(bench_blockwise bench_blockwise.cpp)
target_link_libraries(bench_blockwise PRIVATE hexquant::blockwise hexquant::pipeline
  hexquant::generate nlohmann_json::nlohmann_json hexquant_flags)
target_compile_definitions(bench_blockwise PRIVATE HEXQUANT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
# bench_scale: every stage's growth over refine levels and hex counts (issue 17).
add_executable(bench_scale bench_scale.cpp)
target_link_libraries(bench_scale PRIVATE hexquant::pipeline hexquant::generate TBB::tbb hexquant_flags)
target_compile_definitions(bench_scale PRIVATE HEXQUANT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
