#pragma once
// Minimal raster drawing for the small envs' render(): filled rectangles, discs and thick line
// segments on an Image, in pixel coordinates (x right, y down). Enough for a pendulum, a cart or
// a point in a plane; no anti-aliasing.
#include <array>
#include <cstdint>

#include "core/image.hpp"

namespace rlrepro::draw {

using Rgb = std::array<uint8_t, 3>;

void fill(Image& img, Rgb c);
void fill_rect(Image& img, double x0, double y0, double x1, double y1, Rgb c);
void fill_disc(Image& img, double cx, double cy, double r, Rgb c);
void thick_line(Image& img, double x0, double y0, double x1, double y1, double width, Rgb c);

}  // namespace rlrepro::draw
