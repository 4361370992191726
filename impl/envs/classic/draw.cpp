#include "envs/classic/draw.hpp"

#include <algorithm>
#include <cmath>

namespace rlrepro::draw {

namespace {
void put(Image& img, int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
  uint8_t* p = img.pixel(x, y);
  p[0] = c[0];
  p[1] = c[1];
  p[2] = c[2];
}
}  // namespace

void fill(Image& img, Rgb c) {
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) put(img, x, y, c);
}

void fill_rect(Image& img, double x0, double y0, double x1, double y1, Rgb c) {
  const int xa = static_cast<int>(std::floor(std::min(x0, x1))), xb = static_cast<int>(std::ceil(std::max(x0, x1)));
  const int ya = static_cast<int>(std::floor(std::min(y0, y1))), yb = static_cast<int>(std::ceil(std::max(y0, y1)));
  for (int y = std::max(ya, 0); y < std::min(yb, img.height); ++y)
    for (int x = std::max(xa, 0); x < std::min(xb, img.width); ++x) put(img, x, y, c);
}

void fill_disc(Image& img, double cx, double cy, double r, Rgb c) {
  for (int y = std::max(0, int(cy - r - 1)); y <= std::min(img.height - 1, int(cy + r + 1)); ++y)
    for (int x = std::max(0, int(cx - r - 1)); x <= std::min(img.width - 1, int(cx + r + 1)); ++x)
      if ((x + 0.5 - cx) * (x + 0.5 - cx) + (y + 0.5 - cy) * (y + 0.5 - cy) <= r * r) put(img, x, y, c);
}

void thick_line(Image& img, double x0, double y0, double x1, double y1, double width, Rgb c) {
  const double dx = x1 - x0, dy = y1 - y0, len2 = dx * dx + dy * dy;
  const double h = width / 2;
  const int xa = std::max(0, int(std::min(x0, x1) - h - 1)), xb = std::min(img.width - 1, int(std::max(x0, x1) + h + 1));
  const int ya = std::max(0, int(std::min(y0, y1) - h - 1)), yb = std::min(img.height - 1, int(std::max(y0, y1) + h + 1));
  for (int y = ya; y <= yb; ++y)
    for (int x = xa; x <= xb; ++x) {
      const double px = x + 0.5 - x0, py = y + 0.5 - y0;
      const double t = len2 > 0 ? std::clamp((px * dx + py * dy) / len2, 0.0, 1.0) : 0.0;
      const double ex = px - t * dx, ey = py - t * dy;
      if (ex * ex + ey * ey <= h * h) put(img, x, y, c);
    }
}

}  // namespace rlrepro::draw
