# One static library per stage (src/<stage>/, public header <stage>/<stage>.h), in pipeline order.
hexquant_add_stage(core
  SOURCES core/rational.cpp core/octahedral.cpp core/predicates.cpp core/error.cpp core/log.cpp
  DEPS PkgConfig::GMPXX)
hexquant_add_stage(mesh SOURCES mesh/tet_mesh.cpp DEPS hexquant::core)
hexquant_add_stage(io SOURCES io/hexex.cpp io/hex_mesh_io.cpp io/hex_mesh_write.cpp io/files.cpp
  DEPS hexquant::core)
hexquant_add_stage(param SOURCES param/param_mesh.cpp param/analysis.cpp
  DEPS hexquant::mesh hexquant::io)
hexquant_add_stage(generate SOURCES generate/builder.cpp generate/shapes.cpp generate/polycube.cpp
  generate/refine.cpp DEPS hexquant::param)
hexquant_add_stage(trace SOURCES trace/refine_mesh.cpp trace/tracer.cpp trace/spawn.cpp
  trace/blocks.cpp trace/complex.cpp trace/trace.cpp trace/complex_for.cpp DEPS hexquant::mc)
hexquant_add_stage(mc SOURCES mc/build.cpp mc/build_blocks.cpp mc/build_arcs.cpp mc/build_patches.cpp
  mc/build_incidence.cpp mc/build_critical.cpp mc/queries.cpp mc/validate.cpp mc/validate_graph.cpp
  mc/vtk.cpp DEPS hexquant::param)
hexquant_add_stage(seamless SOURCES seamless/check.cpp seamless/snap.cpp seamless/edges.cpp
  seamless/system.cpp seamless/solve.cpp seamless/sanitize.cpp DEPS hexquant::param)
hexquant_add_stage(untangle
  SOURCES untangle/untangle.cpp untangle/energy.cpp untangle/assembly.cpp untangle/spd_solver.cpp
  DEPS hexquant::core Eigen3::Eigen hexquant_cholmod TBB::tbb)
hexquant_add_stage(igm
  SOURCES igm/igm.cpp igm/cut_mesh.cpp igm/elimination.cpp igm/system.cpp igm/numeric.cpp
    igm/barrier.cpp igm/check.cpp igm/constraints.cpp
  DEPS hexquant::param hexquant::untangle Eigen3::Eigen hexquant_cholmod TBB::tbb)
hexquant_add_stage(extract SOURCES extract/extract.cpp extract/quality.cpp
  extract/pieces.cpp extract/structure.cpp extract/distance.cpp
  extract/raster_geom.cpp extract/raster.cpp extract/raster_cells.cpp
  DEPS hexquant::igm TBB::tbb)
hexquant_add_stage(quantize SOURCES quantize/integer_program.cpp quantize/qchart.cpp
  quantize/entities.cpp quantize/separation.cpp quantize/topology.cpp quantize/validity.cpp
  quantize/quantize.cpp quantize/path_constraints.cpp DEPS hexquant::mc PkgConfig::CBC)
hexquant_add_stage(pipeline SOURCES pipeline/pipeline.cpp
  DEPS hexquant::seamless hexquant::trace hexquant::mc hexquant::quantize hexquant::igm
  hexquant::extract)


# The command-line interface: one cmd_<name>.cpp per command.
set(HEXQUANT_CLI_SOURCES cli/cli.cpp cli/common.cpp cli/cmd_info.cpp)
list(APPEND HEXQUANT_CLI_SOURCES cli/cmd_generate.cpp cli/cmd_refine.cpp)
list(APPEND HEXQUANT_CLI_SOURCES cli/cmd_mc.cpp cli/complex_source.cpp)
list(APPEND HEXQUANT_CLI_SOURCES cli/cmd_extract.cpp cli/extract_report.cpp)
list(APPEND HEXQUANT_CLI_SOURCES cli/cmd_sanitize.cpp)
list(APPEND HEXQUANT_CLI_SOURCES cli/cmd_trace.cpp)
list(APPEND HEXQUANT_CLI_SOURCES cli/cmd_quantize.cpp)
list(APPEND HEXQUANT_CLI_SOURCES cli/cmd_igm.cpp)
list(APPEND HEXQUANT_CLI_SOURCES cli/cmd_mesh.cpp)
hexquant_add_stage(cli SOURCES ${HEXQUANT_CLI_SOURCES}
  DEPS hexquant::param hexquant::generate hexquant::seamless hexquant::trace hexquant::mc
  hexquant::extract hexquant::quantize hexquant::igm hexquant::pipeline
  CLI11::CLI11 nlohmann_json::nlohmann_json)
