#pragma once
// A small SVG plot: polylines and markers in data coordinates, fitted to the picture, y up, in a
// frame with ticks and their values on both axes.

#include <string>
#include <vector>

#include <glm/vec2.hpp>

namespace vkinterp::cli {

class svg_plot {
 public:
  // Curves keep their shape (one scale for x and y); graphs of functions (`graph`) fill the
  // panel and get axes with their ranges.
  svg_plot(int width, int height, std::string title, bool graph = false);

  void polyline(std::vector<glm::dvec2> points, std::string colour, double stroke_width = 1.5);
  void markers(std::vector<glm::dvec2> points, std::string colour, double radius = 3.0);
  void legend(std::string label, std::string colour);
  // The axes' names, under the x axis and beside the y axis.
  void axes(std::string x_label, std::string y_label);
  // A line of text under the plot.
  void note(std::string text);
  // The whole document; with an offset, an <svg> element to nest in another document.
  std::string render(int x = -1, int y = -1) const;
  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }

 private:
  struct series {
    std::vector<glm::dvec2> points;
    std::string colour;
    double size;
    bool line;
  };
  int width_, height_;
  std::string title_;
  bool graph_;
  std::vector<series> series_;
  std::vector<std::pair<std::string, std::string>> legend_;
  std::string x_label_, y_label_, note_;
};

// About `target` round values (1, 2 or 5 times a power of ten apart) from lo to hi, both
// included where they are round; none when hi <= lo or either is not finite.
std::vector<double> ticks(double lo, double hi, int target = 6);

// Plots side by side, `columns` to a row, in one document.
std::string render_grid(const std::vector<svg_plot>& plots, int columns, const std::string& title);

// A distinct colour for series i.
std::string palette(std::size_t i);

}  // namespace vkinterp::cli
