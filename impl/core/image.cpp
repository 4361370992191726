#include "core/image.hpp"

#include <png.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace rlrepro {

namespace {
void append_to_string(png_structp png, png_bytep data, png_size_t n) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), n);
}
void flush_nothing(png_structp) {}
}  // namespace

void write_png(const std::filesystem::path& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 || image.rgb.size() != size_t(image.width) * image.height * 3)
    fail("write_png ", path.string(), ": image has inconsistent size");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) fail("write_png: libpng initialisation failed");
  std::string bytes;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    fail("write_png ", path.string(), ": libpng error");
  }
  png_set_write_fn(png, &bytes, append_to_string, flush_nothing);
  png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y)
    png_write_row(png, const_cast<png_bytep>(image.pixel(0, y)));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  write_file_atomic(path, bytes);
}

Image read_png(const std::filesystem::path& path) {
  png_image img;
  std::memset(&img, 0, sizeof(img));
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, path.c_str()))
    fail("read_png ", path.string(), ": ", img.message);
  img.format = PNG_FORMAT_RGB;
  Image out(static_cast<int>(img.width), static_cast<int>(img.height));
  if (!png_image_finish_read(&img, nullptr, out.rgb.data(), 0, nullptr))
    fail("read_png ", path.string(), ": ", img.message);
  return out;
}

Image contact_sheet(const std::vector<Image>& frames, int columns, int gap, uint8_t background) {
  if (frames.empty()) fail("contact_sheet: no frames");
  columns = std::max(1, std::min<int>(columns, static_cast<int>(frames.size())));
  const int rows = (static_cast<int>(frames.size()) + columns - 1) / columns;
  int fw = 0, fh = 0;
  for (const auto& f : frames) {
    fw = std::max(fw, f.width);
    fh = std::max(fh, f.height);
  }
  Image sheet(columns * fw + (columns + 1) * gap, rows * fh + (rows + 1) * gap, background);
  for (size_t i = 0; i < frames.size(); ++i) {
    const int ox = gap + static_cast<int>(i % columns) * (fw + gap);
    const int oy = gap + static_cast<int>(i / columns) * (fh + gap);
    const Image& f = frames[i];
    for (int y = 0; y < f.height; ++y) std::memcpy(sheet.pixel(ox, oy + y), f.pixel(0, y), size_t(f.width) * 3);
  }
  return sheet;
}

}  // namespace rlrepro
