#include "tests/plots/svg_check.h"

#include <cstdarg>
#include <cstdio>
#include <sstream>

#include <libxml/parser.h>
#include <libxml/tree.h>

namespace ra::plots::testing {
namespace {

void CollectError(void* ctx, const char* fmt, ...) {
  auto* out = static_cast<std::string*>(ctx);
  char buf[512];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  *out += buf;
}

std::string Str(const xmlChar* s) { return s == nullptr ? "" : reinterpret_cast<const char*>(s); }

void Walk(xmlNode* node, SvgDoc& doc) {
  for (xmlNode* n = node; n != nullptr; n = n->next) {
    if (n->type != XML_ELEMENT_NODE) continue;
    const std::string name = Str(n->name);
    doc.elements[name]++;
    if (xmlChar* s = xmlGetProp(n, BAD_CAST "data-series")) {
      doc.series.push_back(Str(s));
      xmlFree(s);
    }
    if (xmlChar* c = xmlGetProp(n, BAD_CAST "class")) {
      std::istringstream tokens(Str(c));
      for (std::string t; tokens >> t;) doc.classes[t]++;
      xmlFree(c);
    }
    if (name == "text" || name == "title") {
      xmlChar* content = xmlNodeGetContent(n);
      doc.texts.push_back(Str(content));
      xmlFree(content);
    }
    Walk(n->children, doc);
  }
}

}  // namespace

SvgDoc ParseSvg(const std::string& svg) {
  SvgDoc doc;
  xmlSetGenericErrorFunc(&doc.error, CollectError);
  xmlDoc* x = xmlReadMemory(svg.data(), static_cast<int>(svg.size()), "plot.svg", "UTF-8", XML_PARSE_NONET);
  xmlSetGenericErrorFunc(nullptr, nullptr);
  if (x == nullptr) return doc;
  doc.well_formed = doc.error.empty();
  xmlNode* root = xmlDocGetRootElement(x);
  if (root != nullptr) {
    doc.root = Str(root->name);
    Walk(root, doc);
  }
  xmlFreeDoc(x);
  return doc;
}

}  // namespace ra::plots::testing
