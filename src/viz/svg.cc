#include "viz/svg.h"

#include <cstdio>

#include "core/text.h"

namespace mfgp::viz {

namespace {

std::string Num(double v) { return StringPrintf("%.2f", v); }

std::string Attributes(const Style& s) {
  std::string a = " stroke=\"" + s.stroke + "\" stroke-width=\"" + Num(s.stroke_width) + "\" fill=\"" + s.fill + "\"";
  if (s.opacity < 1.0) a += " opacity=\"" + Num(s.opacity) + "\"";
  return a;
}

}  // namespace

Svg::Svg(double width, double height) : width_(width), height_(height) {}

void Svg::Line(double x1, double y1, double x2, double y2, const Style& style) {
  body_ += "<line x1=\"" + Num(x1) + "\" y1=\"" + Num(y1) + "\" x2=\"" + Num(x2) + "\" y2=\"" + Num(y2) + "\"" +
           Attributes(style) + " stroke-linecap=\"round\"/>\n";
}

void Svg::Polyline(const std::vector<double>& xy, const Style& style) {
  std::string points;
  for (std::size_t i = 0; i + 1 < xy.size(); i += 2) points += (i ? " " : "") + Num(xy[i]) + "," + Num(xy[i + 1]);
  body_ += "<polyline points=\"" + points + "\"" + Attributes(style) + " stroke-linejoin=\"round\"/>\n";
}

void Svg::Polygon(const std::vector<double>& xy, const Style& style) {
  std::string points;
  for (std::size_t i = 0; i + 1 < xy.size(); i += 2) points += (i ? " " : "") + Num(xy[i]) + "," + Num(xy[i + 1]);
  body_ += "<polygon points=\"" + points + "\"" + Attributes(style) + " stroke-linejoin=\"round\"/>\n";
}

void Svg::Circle(double cx, double cy, double r, const Style& style) {
  body_ += "<circle cx=\"" + Num(cx) + "\" cy=\"" + Num(cy) + "\" r=\"" + Num(r) + "\"" + Attributes(style) + "/>\n";
}

void Svg::Rect(double x, double y, double w, double h, const Style& style) {
  body_ += "<rect x=\"" + Num(x) + "\" y=\"" + Num(y) + "\" width=\"" + Num(w) + "\" height=\"" + Num(h) + "\"" +
           Attributes(style) + "/>\n";
}

void Svg::Text(double x, double y, const std::string& text, double size, const std::string& anchor,
               const std::string& fill) {
  body_ += "<text x=\"" + Num(x) + "\" y=\"" + Num(y) + "\" font-size=\"" + Num(size) + "\" text-anchor=\"" + anchor +
           "\" fill=\"" + fill + "\">" + EscapeXml(text) + "</text>\n";
}

std::string Svg::str() const {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" +
         Num(width_) + "\" height=\"" + Num(height_) + "\" viewBox=\"0 0 " + Num(width_) + " " + Num(height_) +
         "\" font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n" + body_ + "</svg>\n";
}

const char* SeriesColour(int i) {
  static const char* const kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                         "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  return kPalette[((i % 10) + 10) % 10];
}

std::string EscapeXml(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace mfgp::viz
