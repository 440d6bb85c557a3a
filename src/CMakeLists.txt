hexquant_add_stage(core
  SOURCES core/rational.cpp core/octahedral.cpp core/predicates.cpp core/error.cpp core/log.cpp
  DEPS PkgConfig::GMPXX)
hexquant_add_stage(mesh SOURCES mesh/tet_mesh.cpp DEPS hexquant::core)
hexquant_add_stage(io SOURCES io/hexex.cpp DEPS hexquant::core)
hexquant_add_stage(param SOURCES param/param_mesh.cpp param/analysis.cpp
  DEPS hexquant::mesh hexquant::io)
hexquant_add_stage(trace SOURCES trace/refine_mesh.cpp trace/tracer.cpp trace/spawn.cpp
  trace/blocks.cpp trace/complex.cpp trace/trace.cpp DEPS hexquant::param)
hexquant_add_stage(cli SOURCES cli/cli.cpp cli/common.cpp cli/cmd_info.cpp cli/cmd_trace.cpp
  DEPS hexquant::param hexquant::trace CLI11::CLI11 nlohmann_json::nlohmann_json)
