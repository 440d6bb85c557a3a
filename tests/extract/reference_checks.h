// SPDX-License-Identifier: MIT
// The previous, sorting-based implementation of check_hex_mesh(), as a reference in the tests.
#pragma once

#include "extract/extract.h"

namespace hexquant::test {

HexMeshReport reference_check_hex_mesh(const HexMesh& m, const MapReference& ref,
                                       const CheckOptions& options = {});

}  // namespace hexquant::test
