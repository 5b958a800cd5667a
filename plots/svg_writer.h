// A small SVG (XML) writer of our own: elements with attributes, text content and a
// closing stack. Every attribute value and text is escaped and made valid UTF-8 /
// valid XML characters here, so user strings (reward names, sources) can be passed in
// as they are: no renderer ever builds markup by concatenation.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ra::plots {

// Attribute: a fixed name from our code (checked: letters, digits, "-", ":") and any value.
struct Attr {
  std::string_view name;
  std::string value;
};
using Attrs = std::vector<Attr>;

// Coordinates and lengths: fixed two decimals, locale-independent ("12.5", "-3", "0").
std::string Num(double value);

// `text` as XML character data or attribute value: & < > " ' escaped, invalid UTF-8
// replaced by U+FFFD, characters XML 1.0 forbids (C0 controls but tab/LF/CR) dropped.
std::string EscapeXml(std::string_view text);

// At most `max_chars` code points of (valid UTF-8) `text`, with "…" when cut.
std::string Ellipsize(std::string_view text, int max_chars);

class SvgWriter {
 public:
  // Opens <svg> with the viewBox, role="img", and an accessible <title>/<desc>.
  SvgWriter(double width, double height, std::string_view title, std::string_view desc = "");

  void Open(std::string_view tag, const Attrs& attrs = {});  // <tag …>
  void Close();                                       // closes the innermost open tag
  void Empty(std::string_view tag, const Attrs& attrs = {});  // <tag …/>
  // <tag …>text</tag>; the text is escaped.
  void Element(std::string_view tag, const Attrs& attrs, std::string_view text);
  // Convenience: <text x y [class] [text-anchor]>…</text>.
  void Label(double x, double y, std::string_view text, std::string_view anchor = "start",
             std::string_view css_class = "", double rotate_deg = 0);

  double width() const { return width_; }
  double height() const { return height_; }

  // Closes <svg>; every element opened by the caller must have been closed.
  std::string Finish();

 private:
  void StartTag(std::string_view tag, const Attrs& attrs);

  double width_;
  double height_;
  std::string out_;
  std::vector<std::string> open_;
};

// Builds an SVG path "d" attribute; non-finite points break the line.
class PathData {
 public:
  void MoveTo(double x, double y);
  void LineTo(double x, double y);
  // LineTo, or MoveTo after a break / at the start; NaN or inf coordinates break.
  void Point(double x, double y);
  void Close() { d_ += "Z"; }
  bool empty() const { return d_.empty(); }
  const std::string& str() const { return d_; }

 private:
  std::string d_;
  bool pen_down_ = false;
};

}  // namespace ra::plots
