#pragma once
// An 8-bit RGB image (row-major, top row first) and its PNG encoding; used by the MuJoCo renderer,
// the MinAtar-style games and the report's contact sheets.
#include <cstdint>
#include <filesystem>
#include <vector>

namespace rlrepro {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;  // width * height * 3

  Image() = default;
  Image(int w, int h, uint8_t fill = 0) : width(w), height(h), rgb(size_t(w) * h * 3, fill) {}
  uint8_t* pixel(int x, int y) { return &rgb[(size_t(y) * width + x) * 3]; }
  const uint8_t* pixel(int x, int y) const { return &rgb[(size_t(y) * width + x) * 3]; }
};

void write_png(const std::filesystem::path& path, const Image& image);  // atomic; throws Error
Image read_png(const std::filesystem::path& path);                      // RGB8; throws Error
// Frames side by side in a grid of `columns`, separated by `gap` pixels of `background`.
Image contact_sheet(const std::vector<Image>& frames, int columns, int gap = 4, uint8_t background = 255);

}  // namespace rlrepro
