// Reading and writing images. Writes are atomic: the image goes to a temporary
// file beside the target, which is renamed over it only once complete, so a
// failed or interrupted write never leaves a half-written file in its place.
#pragma once

#include "frustra/export.h"

#include "frustra/film.h"

#include <string>
#include <vector>

namespace frustra {

// OpenEXR, 32-bit float R, G, B.
FRUSTRA_API void write_exr(const std::string& path, const Film& film);
FRUSTRA_API Film read_exr(const std::string& path);

// A high-dynamic-range image: OpenEXR (.exr) or Radiance RGBE (.hdr), linear.
// Throws IoError naming the file when it is neither or cannot be read.
FRUSTRA_API Film read_hdr_image(const std::string& path);

// 8-bit sRGB PNG preview: radiance times 2^exposure, sRGB transfer curve.
FRUSTRA_API void write_png(const std::string& path, const Film& film, double exposure = 0.0);

// A grey-scale PNG as bytes, row 0 at the top (for masks).
FRUSTRA_API std::vector<unsigned char> read_png_gray(const std::string& path, int& width, int& height);

// Writes text atomically, as the images are.
FRUSTRA_API void write_text_file(const std::string& path, const std::string& text);

// Decodes an image file held in memory (PNG, JPEG and the other formats stb
// reads) to 8-bit RGBA, rows top first. False, with the reason in `error`,
// when it cannot.
struct FRUSTRA_API Rgba8Image {
  int width = 0, height = 0;
  std::vector<unsigned char> rgba;
};
FRUSTRA_API bool decode_image(const unsigned char* bytes, std::size_t size, Rgba8Image& out, std::string& error);

}  // namespace frustra
