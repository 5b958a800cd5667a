// The gate's verdict as a JUnit XML report, the format CI systems (GitLab, Jenkins, GitHub
// test reporters) show as test results: one <testsuite> for the gate, one <testcase> per
// rule, a <failure> carrying the reason for every failed rule.
#pragma once

#include <string>

#include "gate/verdict.h"

namespace ra::gate {

struct JUnitInfo {
  std::string candidate;  // names shown in the suite name
  std::string baseline;
  double time_s = 0;      // the gate's wall time
};

std::string JUnitXml(const Verdict& verdict, const JUnitInfo& info);

// Text escaped for XML character data and attribute values.
std::string XmlEscape(const std::string& text);

}  // namespace ra::gate
