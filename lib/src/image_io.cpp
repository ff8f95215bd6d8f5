#include "frustra/image_io.h"

#include "frustra/errors.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfTestFile.h>
#include <stb_image.h>
#include <stb_image_write.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <unistd.h>

namespace frustra {
namespace {

// Writes through `write` into a temporary file beside `path`, then renames it
// into place. On failure the temporary file is removed and the target untouched.
void write_atomically(const std::string& path, const std::function<void(const std::string&)>& write) {
  static std::atomic<unsigned> counter{0};
  const std::filesystem::path target(path);
  // Hidden, beside the target (so the rename stays on one file system), unique
  // per process and call.
  std::string name = ".";
  name += target.filename().string();
  name += ".tmp" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
  const std::string tmp = (target.parent_path() / name).string();
  try {
    write(tmp);
    std::error_code ec;
    std::filesystem::rename(tmp, target, ec);
    if (ec) throw IoError(path + ": cannot move the finished file into place: " + ec.message());
  } catch (const IoError&) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  } catch (const std::exception& e) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw IoError(path + ": cannot write: " + e.what());
  }
}

double srgb_encode(double v) {
  v = std::clamp(v, 0.0, 1.0);
  return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
}

}  // namespace

void write_exr(const std::string& path, const Film& film) {
  write_atomically(path, [&](const std::string& tmp) {
    std::vector<float> r(film.pixels.size()), g(r.size()), b(r.size());
    for (std::size_t i = 0; i < r.size(); ++i) {
      r[i] = float(film.pixels[i].x);
      g[i] = float(film.pixels[i].y);
      b[i] = float(film.pixels[i].z);
    }
    Imf::Header header(film.width, film.height);
    header.channels().insert("R", Imf::Channel(Imf::FLOAT));
    header.channels().insert("G", Imf::Channel(Imf::FLOAT));
    header.channels().insert("B", Imf::Channel(Imf::FLOAT));
    Imf::OutputFile file(tmp.c_str(), header);
    Imf::FrameBuffer fb;
    const std::size_t xs = sizeof(float), ys = sizeof(float) * film.width;
    fb.insert("R", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(r.data()), xs, ys));
    fb.insert("G", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(g.data()), xs, ys));
    fb.insert("B", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(b.data()), xs, ys));
    file.setFrameBuffer(fb);
    file.writePixels(film.height);
  });
}

Film read_exr(const std::string& path) {
  try {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i dw = file.header().dataWindow();
    const int w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
    std::vector<float> r(std::size_t(w) * h), g(r.size()), b(r.size());
    Imf::FrameBuffer fb;
    const std::size_t xs = sizeof(float), ys = sizeof(float) * w;
    const std::ptrdiff_t origin = -(std::ptrdiff_t(dw.min.x) + std::ptrdiff_t(dw.min.y) * w);
    fb.insert("R", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(r.data() + origin), xs, ys));
    fb.insert("G", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(g.data() + origin), xs, ys));
    fb.insert("B", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(b.data() + origin), xs, ys));
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    Film film(w, h);
    for (std::size_t i = 0; i < r.size(); ++i) film.pixels[i] = Spectrum(r[i], g[i], b[i]);
    return film;
  } catch (const std::exception& e) {
    throw IoError(path + ": cannot read OpenEXR image: " + e.what());
  }
}

Film read_hdr_image(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw IoError(path + ": no such file");
  if (Imf::isOpenExrFile(path.c_str())) return read_exr(path);
  if (!stbi_is_hdr(path.c_str()))
    throw IoError(path + ": not an OpenEXR or Radiance HDR image (an environment map must be linear)");
  int w = 0, h = 0, channels = 0;
  float* data = stbi_loadf(path.c_str(), &w, &h, &channels, 3);
  if (!data) throw IoError(path + ": cannot read Radiance HDR image: " + stbi_failure_reason());
  Film film(w, h);
  for (std::size_t i = 0; i < film.pixels.size(); ++i)
    film.pixels[i] = Spectrum(data[3 * i], data[3 * i + 1], data[3 * i + 2]);
  stbi_image_free(data);
  return film;
}

void write_png(const std::string& path, const Film& film, double exposure) {
  write_atomically(path, [&](const std::string& tmp) {
    const double scale = std::exp2(exposure);
    std::vector<std::uint8_t> bytes(film.pixels.size() * 3);
    for (std::size_t i = 0; i < film.pixels.size(); ++i)
      for (int c = 0; c < 3; ++c)
        bytes[3 * i + c] = std::uint8_t(std::lround(255.0 * srgb_encode(film.pixels[i][c] * scale)));
    if (!stbi_write_png(tmp.c_str(), film.width, film.height, 3, bytes.data(), film.width * 3))
      throw IoError(path + ": cannot write PNG");
  });
}

std::vector<unsigned char> read_png_gray(const std::string& path, int& width, int& height) {
  int channels = 0;
  unsigned char* data = stbi_load(path.c_str(), &width, &height, &channels, 1);
  if (!data) throw IoError(path + ": cannot read image: " + stbi_failure_reason());
  std::vector<unsigned char> out(data, data + std::size_t(width) * height);
  stbi_image_free(data);
  return out;
}

bool decode_image(const unsigned char* bytes, std::size_t size, Rgba8Image& out, std::string& error) {
  if (size > std::size_t(std::numeric_limits<int>::max())) {
    error = "image too large";
    return false;
  }
  int w = 0, h = 0, channels = 0;
  unsigned char* data = stbi_load_from_memory(bytes, int(size), &w, &h, &channels, 4);
  if (!data) {
    error = stbi_failure_reason();
    return false;
  }
  out.width = w;
  out.height = h;
  out.rgba.assign(data, data + std::size_t(w) * h * 4);
  stbi_image_free(data);
  return true;
}

void write_text_file(const std::string& path, const std::string& text) {
  write_atomically(path, [&](const std::string& tmp) {
    std::ofstream os(tmp, std::ios::binary);
    os << text;
    os.close();
    if (!os) throw IoError(path + ": cannot write");
  });
}

}  // namespace frustra
