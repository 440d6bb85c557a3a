// SPDX-License-Identifier: MIT
// libFuzzer target: the .hexex reader, the topology build and (for small meshes) the exact
// analysis on arbitrary bytes. Build with clang (README "Fuzzing"):
//   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DHEXQUANT_LIBFUZZER=ON \
//     -DHEXQUANT_WERROR=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo
//   cmake --build build-fuzz --target fuzz_hexex_reader
//   build-fuzz/bin/fuzz_hexex_reader -max_total_time=600 -rss_limit_mb=2048 CORPUS_DIR
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "param/param.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto file = hexquant::parse_hexex(text, "fuzz-input");
  if (!file) return 0;
  auto pm = hexquant::make_param_mesh(std::move(file).value());
  if (!pm) return 0;
  if (pm->mesh.n_tets() <= 5000) (void)hexquant::analyze(*pm);
  return 0;
}
