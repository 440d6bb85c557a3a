// SPDX-License-Identifier: MIT
// Shared by `hexquant render` and `hexquant mesh --png`: a hex mesh picture as PNG bytes.
#pragma once

#include <string>
#include <vector>

#include "cli/common.h"
#include "mesh/hex_mesh.h"

namespace hexquant::cli {

struct PngCliOptions {
  std::string path;  // empty: no picture
  std::string view = "iso", cut = "none";
  std::vector<int> size{1600, 1200};
};

/// --png, --png-view, --png-cut, --png-size.
void add_png_options(CLI::App* cmd, PngCliOptions& o);
/// Usage error for a bad view, cut or size (checked before any work is done).
Result<bool> check_png_options(const PngCliOptions& o);
/// The picture `hexquant render MESH --what mesh` draws (scaled-Jacobian colours), as PNG bytes.
Result<std::string> hex_mesh_png(const HexMesh& mesh, const PngCliOptions& o,
                                 const std::string& title);

}  // namespace hexquant::cli
