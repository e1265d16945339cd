#include "cli/svg.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <glm/common.hpp>

namespace vkinterp::cli {

namespace {

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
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

}  // namespace

svg_plot::svg_plot(int width, int height, std::string title, bool graph)
    : width_(width), height_(height), title_(std::move(title)), graph_(graph) {}

void svg_plot::polyline(std::vector<glm::dvec2> points, std::string colour, double stroke_width) {
  series_.push_back({std::move(points), std::move(colour), stroke_width, true});
}

void svg_plot::markers(std::vector<glm::dvec2> points, std::string colour, double radius) {
  series_.push_back({std::move(points), std::move(colour), radius, false});
}

void svg_plot::legend(std::string label, std::string colour) {
  legend_.emplace_back(std::move(label), std::move(colour));
}

void svg_plot::axes(std::string x_label, std::string y_label) {
  x_label_ = std::move(x_label);
  y_label_ = std::move(y_label);
}

void svg_plot::note(std::string text) {
  note_ = std::move(text);
}

std::vector<double> ticks(double lo, double hi, int target) {
  std::vector<double> out;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi) || target < 1) return out;
  const double raw = (hi - lo) / target, magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * magnitude;
    if (step >= raw) break;
  }
  if (!(step > 0) || !std::isfinite(step)) return out;
  // A value within a billionth of a step of an end counts as on it; beyond 2^52 steps from 0,
  // k + 1 would not advance.
  const double slack = 1e-9 * step;
  if (std::fabs(lo / step) > 4503599627370496.0 || std::fabs(hi / step) > 4503599627370496.0) return out;
  for (double k = std::ceil((lo - slack) / step); k * step <= hi + slack; k += 1) {
    out.push_back(std::fabs(k) < 0.5 ? 0.0 : k * step);  // no -0
    if (out.size() > 100) break;
  }
  return out;
}

std::string svg_plot::render(int x, int y) const {
  glm::dvec2 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  for (const series& s : series_) {
    for (const glm::dvec2& p : s.points) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
  }
  if (!(lo.x <= hi.x)) lo = glm::dvec2(0), hi = glm::dvec2(1);
  const bool small = width_ < 500;
  const double left = (small ? 52 : 72) + (y_label_.empty() ? 0 : 16), right = small ? 16 : 40;
  const double top = (small ? 36 : 50) + 18.0 * static_cast<double>(legend_.size()) + 12;
  const double bottom = 36 + (x_label_.empty() ? 0 : 16) + (note_.empty() ? 0 : 18);
  const double span = std::max({hi.x - lo.x, hi.y - lo.y, 1e-30});
  glm::dvec2 scale((width_ - left - right) / std::max(hi.x - lo.x, span * 1e-3),
                   (height_ - top - bottom) / std::max(hi.y - lo.y, span * 1e-3));
  if (!graph_) scale = glm::dvec2(std::min(scale.x, scale.y));
  const glm::dvec2 centre = (lo + hi) * 0.5;
  auto map = [&](glm::dvec2 p) {
    return glm::dvec2(left + (width_ - left - right) * 0.5 + (p.x - centre.x) * scale.x,
                      top + (height_ - top - bottom) * 0.5 - (p.y - centre.y) * scale.y);
  };

  const std::string position = x >= 0 ? fmt::format(" x=\"{}\" y=\"{}\"", x, y) : "";
  std::string out = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\"{4} width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\">\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"white\" stroke=\"#ddd\"/>\n"
      "<text x=\"{2}\" y=\"24\" font-family=\"sans-serif\" font-size=\"{5}\">{3}</text>\n",
      width_, height_, small ? 16 : 40, escape(title_), position, small ? 11 : 16);
  double legend_y = (small ? 36 : 50) + 2;
  for (const auto& [label, colour] : legend_) {
    out += fmt::format(
        "<rect x=\"{}\" y=\"{}\" width=\"14\" height=\"4\" fill=\"{}\"/>"
        "<text x=\"{}\" y=\"{}\" font-family=\"sans-serif\" font-size=\"12\">{}</text>\n",
        small ? 16 : 40, legend_y, colour, (small ? 16 : 40) + 20, legend_y + 5, escape(label));
    legend_y += 18;
  }
  // The frame around the plotting area, the zero line of a graph, and the ticks with their values.
  const double frame_left = left, frame_right = width_ - right, frame_top = top, frame_bottom = height_ - bottom;
  auto unmap = [&](glm::dvec2 q) {
    return glm::dvec2(centre.x + (q.x - left - (width_ - left - right) * 0.5) / scale.x,
                      centre.y - (q.y - top - (height_ - top - bottom) * 0.5) / scale.y);
  };
  const glm::dvec2 seen_lo = unmap(glm::dvec2(frame_left, frame_bottom)),
                   seen_hi = unmap(glm::dvec2(frame_right, frame_top));
  out += fmt::format(
      "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"none\" stroke=\"#bbb\"/>\n",
      frame_left, frame_top, frame_right - frame_left, frame_bottom - frame_top);
  if (graph_ && lo.y < 0 && hi.y > 0) {
    const double zy = map(glm::dvec2(0, 0)).y;
    out += fmt::format(
        "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#bbb\" stroke-dasharray=\"4 3\"/>\n",
        frame_left, zy, frame_right, zy);
  }
  const char* tick_text =
      "<text x=\"{:.1f}\" y=\"{:.1f}\" font-family=\"sans-serif\" font-size=\"11\" text-anchor=\"{}\">{}</text>\n";
  const char* tick_line = "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#bbb\"/>\n";
  for (const double v : ticks(seen_lo.x, seen_hi.x, small ? 4 : 7)) {
    const double at = map(glm::dvec2(v, 0)).x;
    out += fmt::format(fmt::runtime(tick_line), at, frame_bottom, at, frame_bottom + 5);
    out += fmt::format(fmt::runtime(tick_text), at, frame_bottom + 17, "middle", fmt::format("{:.6g}", v));
  }
  for (const double v : ticks(seen_lo.y, seen_hi.y, small ? 4 : 6)) {
    const double at = map(glm::dvec2(0, v)).y;
    out += fmt::format(fmt::runtime(tick_line), frame_left - 5, at, frame_left, at);
    out += fmt::format(fmt::runtime(tick_text), frame_left - 8, at + 4, "end", fmt::format("{:.6g}", v));
  }
  if (!x_label_.empty()) {
    out += fmt::format(fmt::runtime(tick_text), (frame_left + frame_right) / 2, frame_bottom + 33, "middle",
                       escape(x_label_));
  }
  if (!y_label_.empty()) {
    out += fmt::format(
        "<text x=\"{0:.1f}\" y=\"{1:.1f}\" font-family=\"sans-serif\" font-size=\"11\" text-anchor=\"middle\" "
        "transform=\"rotate(-90 {0:.1f} {1:.1f})\">{2}</text>\n",
        frame_left - (small ? 40 : 58), (frame_top + frame_bottom) / 2, escape(y_label_));
  }
  if (!note_.empty()) {
    out += fmt::format("<text x=\"{}\" y=\"{}\" font-family=\"sans-serif\" font-size=\"12\" fill=\"#555\">{}</text>\n",
                       small ? 16 : 40, height_ - 10, escape(note_));
  }
  for (const series& s : series_) {
    if (s.line) {
      out +=
          fmt::format("<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"{}\" stroke-linejoin=\"round\" points=\"",
                      s.colour, s.size);
      for (const glm::dvec2& p : s.points) {
        const glm::dvec2 q = map(p);
        out += fmt::format("{:.2f},{:.2f} ", q.x, q.y);
      }
      out += "\"/>\n";
    } else {
      for (const glm::dvec2& p : s.points) {
        const glm::dvec2 q = map(p);
        out += fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"{}\" fill=\"{}\"/>\n", q.x, q.y, s.size, s.colour);
      }
    }
  }
  out += "</svg>\n";
  return out;
}

std::string render_grid(const std::vector<svg_plot>& plots, int columns, const std::string& title) {
  if (plots.empty()) return {};
  const int w = plots[0].width(), h = plots[0].height(), header = 40;
  const int rows = (static_cast<int>(plots.size()) + columns - 1) / columns;
  std::string out = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\">\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      "<text x=\"16\" y=\"26\" font-family=\"sans-serif\" font-size=\"16\">{2}</text>\n",
      w * columns, h * rows + header, escape(title));
  for (std::size_t i = 0; i < plots.size(); ++i) {
    out += plots[i].render(static_cast<int>(i % columns) * w, header + static_cast<int>(i / columns) * h);
  }
  out += "</svg>\n";
  return out;
}

std::string palette(std::size_t i) {
  static const char* const colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                        "#17becf", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22"};
  return colours[i % std::size(colours)];
}

}  // namespace vkinterp::cli
