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
  trace/blocks.cpp trace/complex.cpp trace/trace.cpp trace/complex_for.cpp trace/split.cpp
  trace/local_refine.cpp DEPS hexquant::mc)
hexquant_add_stage(mc SOURCES mc/build.cpp mc/build_blocks.cpp mc/build_arcs.cpp mc/build_patches.cpp
  mc/build_incidence.cpp mc/build_critical.cpp mc/queries.cpp mc/validate.cpp mc/validate_graph.cpp
  mc/vtk.cpp DEPS hexquant::param)
hexquant_add_stage(seamless SOURCES seamless/check.cpp seamless/snap.cpp seamless/edges.cpp
  seamless/system.cpp seamless/solve.cpp seamless/sanitize.cpp seamless/structure.cpp DEPS hexquant::param)
hexquant_add_stage(untangle
  SOURCES untangle/untangle.cpp untangle/energy.cpp untangle/assembly.cpp untangle/spd_solver.cpp
  DEPS hexquant::core Eigen3::Eigen hexquant_cholmod TBB::tbb)
hexquant_add_stage(igm
  SOURCES igm/igm.cpp igm/cut_mesh.cpp igm/elimination.cpp igm/system.cpp igm/numeric.cpp
    igm/freedom.cpp igm/refine.cpp igm/check.cpp igm/constraints.cpp
  DEPS hexquant::param hexquant::untangle hexquant::trace Eigen3::Eigen hexquant_cholmod TBB::tbb)
hexquant_add_stage(extract SOURCES extract/extract.cpp extract/quality.cpp
  extract/pieces.cpp extract/structure.cpp extract/distance.cpp extract/density.cpp
  extract/raster_geom.cpp extract/raster.cpp extract/raster_cells.cpp
  DEPS hexquant::igm TBB::tbb)
hexquant_add_stage(hexmesh SOURCES hexmesh/topology.cpp hexmesh/induce.cpp hexmesh/base_complex.cpp
  hexmesh/centres.cpp DEPS hexquant::param PkgConfig::CBC)
hexquant_add_stage(quantize SOURCES quantize/integer_program.cpp quantize/qchart.cpp quantize/linear_form.cpp
  quantize/entities.cpp quantize/separation.cpp quantize/topology.cpp quantize/validity.cpp
  quantize/quantize.cpp quantize/path_constraints.cpp DEPS hexquant::mc PkgConfig::CBC)
hexquant_add_stage(render SOURCES render/render.cpp render/canvas.cpp render/camera.cpp
  render/font.cpp render/overlay.cpp render/png.cpp render/hex_scene.cpp render/complex_scene.cpp
  render/tet_scene.cpp DEPS hexquant::mc hexquant::extract PkgConfig::PNG)
hexquant_add_stage(optimize SOURCES optimize/hex_validity.cpp optimize/topology.cpp
  optimize/surface.cpp optimize/geometry.cpp optimize/optimize.cpp
  DEPS hexquant::extract hexquant::untangle Eigen3::Eigen TBB::tbb)
hexquant_add_stage(blockwise SOURCES blockwise/blockwise.cpp blockwise/layout.cpp
  blockwise/layout_check.cpp blockwise/layout_loop.cpp blockwise/layout_lp.cpp blockwise/cone.cpp blockwise/clip.cpp
  blockwise/overlay.cpp blockwise/selective.cpp blockwise/round.cpp blockwise/assemble.cpp DEPS hexquant::mc hexquant::igm PkgConfig::CBC)
hexquant_add_stage(pipeline SOURCES pipeline/pipeline.cpp pipeline/requantize.cpp
  DEPS hexquant::seamless hexquant::trace hexquant::mc hexquant::quantize hexquant::igm
  hexquant::extract hexquant::hexmesh hexquant::optimize hexquant::blockwise)


# The command-line interface: one cmd_<name>.cpp per command.
set(HEXQUANT_CLI_SOURCES cli/cli.cpp cli/common.cpp cli/cmd_info.cpp)
list(APPEND HEXQUANT_CLI_SOURCES cli/cmd_generate.cpp cli/cmd_refine.cpp)
list(APPEND HEXQUANT_CLI_SOURCES cli/cmd_mc.cpp cli/complex_source.cpp)
list(APPEND HEXQUANT_CLI_SOURCES cli/cmd_extract.cpp cli/extract_report.cpp)
list(APPEND HEXQUANT_CLI_SOURCES cli/cmd_sanitize.cpp)
list(APPEND HEXQUANT_CLI_SOURCES cli/cmd_trace.cpp)
list(APPEND HEXQUANT_CLI_SOURCES cli/cmd_quantize.cpp)
list(APPEND HEXQUANT_CLI_SOURCES cli/cmd_igm.cpp)
list(APPEND HEXQUANT_CLI_SOURCES cli/cmd_mesh.cpp cli/blockwise_report.cpp)
list(APPEND HEXQUANT_CLI_SOURCES cli/cmd_requantize.cpp)
list(APPEND HEXQUANT_CLI_SOURCES cli/cmd_render.cpp)
list(APPEND HEXQUANT_CLI_SOURCES cli/cmd_optimize.cpp cli/optimize_report.cpp)
hexquant_add_stage(cli SOURCES ${HEXQUANT_CLI_SOURCES}
  DEPS hexquant::param hexquant::generate hexquant::seamless hexquant::trace hexquant::mc
  hexquant::extract hexquant::quantize hexquant::igm hexquant::pipeline hexquant::hexmesh
  hexquant::render hexquant::optimize hexquant::blockwise
  CLI11::CLI11 nlohmann_json::nlohmann_json)
