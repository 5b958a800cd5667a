// Helpers shared by the reward tests.
#pragma once

#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "reward/compiled_reward.h"

namespace ra::reward::testing {

inline std::string ReadSpecFile(const std::string& name) {
  std::ifstream in(std::string(RA_SOURCE_DIR) + "/reward/specs/" + name, std::ios::binary);
  EXPECT_TRUE(in.good()) << name;
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline CompiledReward MustCompile(std::string_view src, const ParamOverrides& o = {}) {
  auto r = Compile(src, o);
  if (!r) {
    ADD_FAILURE() << "compile failed: " << r.error().code << " " << r.error().span.line << ":"
                  << r.error().span.col << " " << r.error().message << "\nsource:\n" << src;
    return *Compile("0");
  }
  return *r;
}

// A plausible in-lane state.
inline StepVars SampleVars() {
  StepVars s;
  s[Var::kD] = 0.3;
  s[Var::kPsi] = -0.2;
  s[Var::kV] = 10;
  s[Var::kVx] = 9.8;
  s[Var::kVy] = 0.4;
  s[Var::kDelta] = 0.1;
  s[Var::kDdelta] = 0.1;
  s[Var::kKappa] = 0.01;
  s[Var::kProgress] = 0.97;
  s[Var::kT] = 12;
  for (int k = 0; k < 8; ++k) s.values[static_cast<std::size_t>(Var::kLook1) + k] = 0.05 * k;
  s[Var::kW] = 1.5;
  return s;
}

}  // namespace ra::reward::testing
