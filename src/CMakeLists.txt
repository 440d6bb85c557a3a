hexquant_add_stage(core
  SOURCES core/rational.cpp core/octahedral.cpp core/predicates.cpp core/error.cpp core/log.cpp
  DEPS PkgConfig::GMPXX)
hexquant_add_stage(mesh SOURCES mesh/tet_mesh.cpp DEPS hexquant::core)
hexquant_add_stage(io SOURCES io/hexex.cpp DEPS hexquant::core)
hexquant_add_stage(param SOURCES param/param_mesh.cpp param/analysis.cpp
  DEPS hexquant::mesh hexquant::io)
hexquant_add_stage(igm
  SOURCES igm/igm.cpp igm/cut_mesh.cpp igm/elimination.cpp igm/system.cpp igm/numeric.cpp
    igm/barrier.cpp igm/check.cpp igm/constraints.cpp
  DEPS hexquant::param Eigen3::Eigen hexquant_cholmod)
hexquant_add_stage(cli SOURCES cli/cli.cpp cli/common.cpp cli/cmd_info.cpp cli/cmd_igm.cpp
  DEPS hexquant::param hexquant::igm CLI11::CLI11 nlohmann_json::nlohmann_json)
