hexquant_add_stage(core
  SOURCES core/rational.cpp core/octahedral.cpp core/predicates.cpp core/error.cpp core/log.cpp
  DEPS PkgConfig::GMPXX)
hexquant_add_stage(mesh SOURCES mesh/tet_mesh.cpp DEPS hexquant::core)
hexquant_add_stage(io SOURCES io/hexex.cpp DEPS hexquant::core)
hexquant_add_stage(param SOURCES param/param_mesh.cpp param/analysis.cpp
  DEPS hexquant::mesh hexquant::io)
hexquant_add_stage(extract SOURCES extract/extract.cpp extract/igm_check.cpp extract/quality.cpp
  extract/pieces.cpp extract/structure.cpp extract/distance.cpp extract/writers.cpp
  DEPS hexquant::param)
hexquant_add_stage(cli SOURCES cli/cli.cpp cli/common.cpp cli/cmd_info.cpp cli/cmd_extract.cpp
  cli/extract_report.cpp
  DEPS hexquant::param hexquant::extract CLI11::CLI11 nlohmann_json::nlohmann_json)
