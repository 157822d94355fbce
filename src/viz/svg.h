// SVG text for pictures (contact sheets, latent plots): an element list written with fixed
// precision, so the same input gives the same bytes. Coordinates in pixels, y down.
#pragma once

#include <string>
#include <vector>

namespace mfgp::viz {

struct Style {
  std::string stroke = "black";
  double stroke_width = 1.0;
  std::string fill = "none";
  double opacity = 1.0;
};

class Svg {
 public:
  Svg(double width, double height);
  void Line(double x1, double y1, double x2, double y2, const Style& style);
  void Polyline(const std::vector<double>& xy, const Style& style);  // x0 y0 x1 y1 ...
  void Polygon(const std::vector<double>& xy, const Style& style);   // closed, filled with style.fill
  void Circle(double cx, double cy, double r, const Style& style);
  void Rect(double x, double y, double w, double h, const Style& style);
  // anchor: "start", "middle" or "end". Text is escaped.
  void Text(double x, double y, const std::string& text, double size = 12, const std::string& anchor = "start",
            const std::string& fill = "black");
  std::string str() const;

 private:
  double width_, height_;
  std::string body_;
};

// A distinguishable colour for series i (a fixed 10-colour palette, cycled).
const char* SeriesColour(int i);

// "&", "<", ">", '"' as XML entities.
std::string EscapeXml(const std::string& text);

}  // namespace mfgp::viz
