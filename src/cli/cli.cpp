// SPDX-License-Identifier: MIT
#include "cli/cli.h"

#include "cli/common.h"

namespace hexquant::cli {

int run(int argc, char** argv) {
  CLI::App app{
      "hexquant: hexahedral meshing by guaranteed-valid quantization of volume parametrizations\n"
      "(Brueckler, Bommes, Campen 2022). Run 'hexquant COMMAND --help' for the options of a "
      "command."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "hexquant 0.1.0");
  Commands commands;
  register_info(app, commands);
  register_generate(app, commands);
  register_refine(app, commands);
  register_mc(app, commands);
  register_extract(app, commands);
  register_sanitize(app, commands);
  register_trace(app, commands);
  register_quantize(app, commands);
  register_igm(app, commands);
  register_mesh(app, commands);
  register_requantize(app, commands);
  register_render(app, commands);
  register_optimize(app, commands);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kUsage;
  }
  for (auto& c : commands) {
    if (c.app->parsed()) return c.run();
  }
  return kUsage;
}

}  // namespace hexquant::cli
