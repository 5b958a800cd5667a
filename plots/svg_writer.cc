#include "plots/svg_writer.h"

#include <charconv>
#include <cmath>
#include <cstdint>

#include "common/check.h"

namespace ra::plots {
namespace {

bool ValidName(std::string_view name) {
  if (name.empty()) return false;
  for (char c : name) {
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '-' || c == ':' || (c >= '0' && c <= '9'))) return false;
  }
  return true;
}

// Length of the valid UTF-8 sequence at text[i] (1..4) and its code point; 0 if invalid.
int DecodeUtf8(std::string_view text, std::size_t i, std::uint32_t* cp) {
  const auto b0 = static_cast<unsigned char>(text[i]);
  if (b0 < 0x80) {
    *cp = b0;
    return 1;
  }
  int len = 0;
  std::uint32_t min = 0;
  if ((b0 & 0xE0) == 0xC0) {
    len = 2, *cp = b0 & 0x1F, min = 0x80;
  } else if ((b0 & 0xF0) == 0xE0) {
    len = 3, *cp = b0 & 0x0F, min = 0x800;
  } else if ((b0 & 0xF8) == 0xF0) {
    len = 4, *cp = b0 & 0x07, min = 0x10000;
  } else {
    return 0;
  }
  if (i + static_cast<std::size_t>(len) > text.size()) return 0;
  for (int k = 1; k < len; ++k) {
    const auto b = static_cast<unsigned char>(text[i + static_cast<std::size_t>(k)]);
    if ((b & 0xC0) != 0x80) return 0;
    *cp = (*cp << 6) | (b & 0x3F);
  }
  if (*cp < min || *cp > 0x10FFFF || (*cp >= 0xD800 && *cp <= 0xDFFF)) return 0;
  return len;
}

// XML 1.0 Char production.
bool XmlChar(std::uint32_t cp) {
  if (cp == 0x9 || cp == 0xA || cp == 0xD) return true;
  if (cp < 0x20) return false;
  if (cp == 0xFFFE || cp == 0xFFFF) return false;
  return true;
}

}  // namespace

std::string Num(double value) {
  if (!std::isfinite(value)) return "0";
  const double rounded = std::round(value * 100.0) / 100.0;
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, rounded == 0 ? 0.0 : rounded,
                           std::chars_format::fixed, 2);
  RA_CHECK(res.ec == std::errc());
  std::string s(buf, res.ptr);
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

std::string EscapeXml(std::string_view text) {
  std::string out;
  out.reserve(text.size() + 8);
  for (std::size_t i = 0; i < text.size();) {
    std::uint32_t cp = 0;
    const int len = DecodeUtf8(text, i, &cp);
    if (len == 0) {
      out += "\xEF\xBF\xBD";  // U+FFFD
      ++i;
      continue;
    }
    if (!XmlChar(cp)) {
      i += static_cast<std::size_t>(len);
      continue;
    }
    switch (cp) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      case '\n': out += "&#10;"; break;
      case '\r': out += "&#13;"; break;
      case '\t': out += "&#9;"; break;
      default: out.append(text.substr(i, static_cast<std::size_t>(len)));
    }
    i += static_cast<std::size_t>(len);
  }
  return out;
}

std::string Ellipsize(std::string_view text, int max_chars) {
  std::string out;
  int chars = 0;
  for (std::size_t i = 0; i < text.size();) {
    std::uint32_t cp = 0;
    const int len = DecodeUtf8(text, i, &cp);
    const std::size_t n = len == 0 ? 1 : static_cast<std::size_t>(len);
    if (chars == max_chars) {
      if (!out.empty()) {
        // Drop the last character to make room for the ellipsis.
        while (!out.empty() && (static_cast<unsigned char>(out.back()) & 0xC0) == 0x80) out.pop_back();
        if (!out.empty()) out.pop_back();
      }
      return out + "\xE2\x80\xA6";
    }
    out.append(text.substr(i, n));
    ++chars;
    i += n;
  }
  return out;
}

SvgWriter::SvgWriter(double width, double height, std::string_view title, std::string_view desc)
    : width_(width), height_(height) {
  out_ = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  StartTag("svg", {{"xmlns", "http://www.w3.org/2000/svg"},
                   {"width", Num(width)},
                   {"height", Num(height)},
                   {"viewBox", "0 0 " + Num(width) + " " + Num(height)},
                   {"role", "img"},
                   {"font-family", "DejaVu Sans, Liberation Sans, Arial, sans-serif"},
                   {"font-size", "12"}});
  out_ += ">\n";
  open_.emplace_back("svg");
  Element("title", {}, title);
  if (!desc.empty()) Element("desc", {}, desc);
  Empty("rect", {{"width", "100%"}, {"height", "100%"}, {"fill", "#ffffff"}});
}

void SvgWriter::StartTag(std::string_view tag, const Attrs& attrs) {
  RA_CHECK(ValidName(tag));
  out_ += '<';
  out_ += tag;
  for (const Attr& a : attrs) {
    RA_CHECK_MSG(ValidName(a.name), "attribute name");
    out_ += ' ';
    out_ += a.name;
    out_ += "=\"";
    out_ += EscapeXml(a.value);
    out_ += '"';
  }
}

void SvgWriter::Open(std::string_view tag, const Attrs& attrs) {
  StartTag(tag, attrs);
  out_ += ">\n";
  open_.emplace_back(tag);
}

void SvgWriter::Close() {
  RA_CHECK_GT(open_.size(), std::size_t{1});  // <svg> is closed by Finish()
  out_ += "</" + open_.back() + ">\n";
  open_.pop_back();
}

void SvgWriter::Empty(std::string_view tag, const Attrs& attrs) {
  StartTag(tag, attrs);
  out_ += "/>\n";
}

void SvgWriter::Element(std::string_view tag, const Attrs& attrs, std::string_view text) {
  StartTag(tag, attrs);
  out_ += '>';
  out_ += EscapeXml(text);
  out_ += "</";
  out_ += tag;
  out_ += ">\n";
}

void SvgWriter::Label(double x, double y, std::string_view text, std::string_view anchor,
                      std::string_view css_class, double rotate_deg) {
  Attrs attrs = {{"x", Num(x)}, {"y", Num(y)}, {"text-anchor", std::string(anchor)}};
  if (!css_class.empty()) attrs.push_back({"class", std::string(css_class)});
  if (rotate_deg != 0) {
    attrs.push_back({"transform", "rotate(" + Num(rotate_deg) + " " + Num(x) + " " + Num(y) + ")"});
  }
  Element("text", attrs, text);
}

std::string SvgWriter::Finish() {
  RA_CHECK_MSG(open_.size() == 1, "unclosed SVG element");
  out_ += "</svg>\n";
  open_.clear();
  return std::move(out_);
}

void PathData::MoveTo(double x, double y) {
  d_ += 'M';
  d_ += Num(x);
  d_ += ' ';
  d_ += Num(y);
  pen_down_ = true;
}

void PathData::LineTo(double x, double y) {
  d_ += 'L';
  d_ += Num(x);
  d_ += ' ';
  d_ += Num(y);
}

void PathData::Point(double x, double y) {
  if (!std::isfinite(x) || !std::isfinite(y)) {
    pen_down_ = false;
    return;
  }
  if (pen_down_) {
    LineTo(x, y);
  } else {
    MoveTo(x, y);
  }
}

}  // namespace ra::plots
