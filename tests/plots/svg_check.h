// Test helper: strict XML parsing of an SVG (libxml2, no network, no entities loaded)
// and queries on the parsed tree.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace ra::plots::testing {

struct SvgDoc {
  bool well_formed = false;
  std::string error;                         // the parser's first message when not well-formed
  std::string root;                          // root element name ("svg")
  std::vector<std::string> series;           // data-series values in document order
  std::map<std::string, int> elements;       // element name → count
  std::map<std::string, int> classes;        // class token → count of elements carrying it
  std::vector<std::string> texts;            // character data of <text> and <title> elements
};

SvgDoc ParseSvg(const std::string& svg);

}  // namespace ra::plots::testing
