#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace fastshade {

// 8-bit RGB image, rows top to bottom, 3 bytes a pixel, no padding; with an optional
// alpha plane (a transparent background, BackgroundMode::kTransparent): one byte a pixel,
// straight (not premultiplied) alpha as PNG stores it.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;
  std::vector<uint8_t> alpha;  // empty: opaque; else width*height bytes

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgb(size_t(w) * size_t(h) * 3, 0) {}
  uint8_t* Pixel(int x, int y) { return &rgb[(size_t(y) * width + x) * 3]; }
  const uint8_t* Pixel(int x, int y) const { return &rgb[(size_t(y) * width + x) * 3]; }
};

enum class ImageFormat { kPng, kPpm };

// Picks the format from the extension (.png, .ppm); throws Error for another one.
ImageFormat ImageFormatFromPath(const std::string& path);

// Writes to a temporary file beside `path` and renames it over `path` only on success,
// so a failure never leaves a partial file. PNG uses a fast compression setting.
void WriteImage(const Image& image, const std::string& path);
// The same in `format` whatever the extension (a thumbnailer's output name is the caller's).
void WriteImage(const Image& image, const std::string& path, ImageFormat format);
// Encodes without touching the file system.
std::vector<uint8_t> EncodePng(const Image& image);
std::vector<uint8_t> EncodePpm(const Image& image);

// Reads a PNG or PPM written by WriteImage (or any 8-bit RGB/RGBA/grey PNG).
Image ReadImage(const std::string& path);

}  // namespace fastshade
