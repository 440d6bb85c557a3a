hexquant_add_stage(core
  SOURCES core/rational.cpp core/octahedral.cpp core/predicates.cpp core/error.cpp core/log.cpp
  DEPS PkgConfig::GMPXX)
hexquant_add_stage(mesh SOURCES mesh/tet_mesh.cpp DEPS hexquant::core)
hexquant_add_stage(io SOURCES io/hexex.cpp DEPS hexquant::core)
hexquant_add_stage(param SOURCES param/param_mesh.cpp param/analysis.cpp
  DEPS hexquant::mesh hexquant::io)
hexquant_add_stage(generate SOURCES generate/builder.cpp generate/shapes.cpp generate/polycube.cpp
  generate/refine.cpp DEPS hexquant::param)
hexquant_add_stage(mc SOURCES mc/build.cpp mc/build_blocks.cpp mc/build_arcs.cpp mc/build_patches.cpp
  mc/build_incidence.cpp mc/build_critical.cpp mc/queries.cpp mc/validate.cpp mc/validate_graph.cpp
  mc/vtk.cpp DEPS hexquant::param)
hexquant_add_stage(cli SOURCES cli/cli.cpp cli/common.cpp cli/cmd_info.cpp cli/cmd_generate.cpp
  cli/cmd_refine.cpp cli/cmd_mc.cpp
  DEPS hexquant::param hexquant::generate hexquant::mc CLI11::CLI11 nlohmann_json::nlohmann_json)
