// SPDX-License-Identifier: MIT
// Shared checks of the MC tests: build + validate, and invariants asserted over all elements.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "mc/mc.h"

namespace hexquant::test {

struct BuiltMc {
  ParamMesh pm;
  ParamAnalysis pa;
  MotorcycleComplex mc;
  McValidation validation;
};

/// Builds and validates; fails the test (with the builder's message) if building fails.
::testing::AssertionResult build_mc(ParamMesh pm, BuiltMc& out);

/// Incidence invariants that every valid complex satisfies (see the .cpp for the list).
void expect_invariants(const BuiltMc& b, const std::string& what);

}  // namespace hexquant::test
