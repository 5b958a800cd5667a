#include "gate/junit.h"

#include <fmt/format.h>

namespace ra::gate {

std::string XmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        // XML 1.0 allows no control characters but tab, newline and carriage return.
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') {
          out += ' ';
        } else {
          out += c;
        }
    }
  }
  return out;
}

std::string JUnitXml(const Verdict& verdict, const JUnitInfo& info) {
  int failures = 0;
  for (const RuleOutcome& o : verdict.rules) failures += o.passed ? 0 : 1;
  const std::string suite = XmlEscape("rewardaudit gate: " + info.candidate + " vs " + info.baseline);
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  xml += fmt::format("<testsuites name=\"rewardaudit gate\" tests=\"{}\" failures=\"{}\" errors=\"0\" time=\"{:.3f}\">\n",
                     verdict.rules.size(), failures, info.time_s);
  xml += fmt::format("  <testsuite name=\"{}\" tests=\"{}\" failures=\"{}\" errors=\"0\" skipped=\"0\" time=\"{:.3f}\">\n",
                     suite, verdict.rules.size(), failures, info.time_s);
  const std::string classname = XmlEscape("rewardaudit.gate." + info.candidate);
  for (const RuleOutcome& o : verdict.rules) {
    xml += fmt::format("    <testcase classname=\"{}\" name=\"{}\" time=\"0\">\n", classname, XmlEscape(o.rule));
    if (!o.passed) {
      xml += fmt::format("      <failure type=\"{}\" message=\"{}\">{}</failure>\n", XmlEscape(o.rule),
                         XmlEscape(o.message), XmlEscape(o.message));
    } else {
      xml += fmt::format("      <system-out>{}</system-out>\n", XmlEscape(o.message));
    }
    xml += "    </testcase>\n";
  }
  xml += "  </testsuite>\n</testsuites>\n";
  return xml;
}

}  // namespace ra::gate
