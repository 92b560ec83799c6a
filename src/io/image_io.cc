// PNG (libspng) and binary PPM encoding, atomic image writes, and image reading.

#include <errno.h>
#include <fcntl.h>
#include <spng.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "fastshade/error.h"
#include "fastshade/image.h"
#include "io/read_file.h"

namespace fastshade {
namespace {

// zlib level 1 and no row filter: on a render (flat background, shaded surfaces) the
// libspng defaults (level 6, adaptive filter choice) take several times as long and save
// less than half of the size. The filter is left out because libspng's byte-at-a-time
// filter loop costs more than it saves zlib on renders, whose flat background already
// makes long matches. What remains is zlib's deflate itself, so a faster PNG would need
// a faster deflate or strips deflated in parallel.
constexpr int kPngCompressionLevel = 1;
constexpr int kPngFilterChoice = SPNG_FILTER_CHOICE_NONE;

// Reading refuses images whose pixels would take more than this: a small compressed PNG
// can claim a huge size, and the allocation would fail (or swap) before decoding does.
constexpr size_t kMaxReadBytes = size_t(1) << 31;
constexpr uint32_t kMaxReadSide = 1u << 16;

std::string ErrnoText(int err) { return std::strerror(err); }

// Checks the invariants of Image that the encoders rely on; `what` names it in messages.
void CheckImage(const Image& image, const std::string& what) {
  if (image.width <= 0 || image.height <= 0) {
    throw Error(what + ": invalid image size " + std::to_string(image.width) + "x" +
                std::to_string(image.height));
  }
  const size_t expected = size_t(image.width) * size_t(image.height) * 3;
  if (image.rgb.size() != expected) {
    throw Error(what + ": image has " + std::to_string(image.rgb.size()) + " bytes, " +
                std::to_string(image.width) + "x" + std::to_string(image.height) + " RGB needs " +
                std::to_string(expected));
  }
  if (!image.alpha.empty() && image.alpha.size() != size_t(image.width) * size_t(image.height))
    throw Error(what + ": image has " + std::to_string(image.alpha.size()) + " alpha bytes, " +
                std::to_string(image.width) + "x" + std::to_string(image.height) + " needs 0 or " +
                std::to_string(size_t(image.width) * size_t(image.height)));
}

struct SpngCtxDeleter {
  void operator()(spng_ctx* ctx) const { spng_ctx_free(ctx); }
};
using SpngCtx = std::unique_ptr<spng_ctx, SpngCtxDeleter>;

std::string SpngText(int err) { return spng_strerror(err); }

std::vector<uint8_t> EncodePngChecked(const Image& image, const std::string& what) {
  SpngCtx ctx(spng_ctx_new(SPNG_CTX_ENCODER));
  if (!ctx) throw Error(what + ": cannot encode PNG: out of memory");
  spng_ihdr ihdr{};
  ihdr.width = uint32_t(image.width);
  ihdr.height = uint32_t(image.height);
  ihdr.bit_depth = 8;
  const bool withAlpha = !image.alpha.empty();
  ihdr.color_type = withAlpha ? SPNG_COLOR_TYPE_TRUECOLOR_ALPHA : SPNG_COLOR_TYPE_TRUECOLOR;
  // PNG interleaves alpha with the colour; Image keeps it in a plane of its own.
  std::vector<uint8_t> rgba;
  if (withAlpha) {
    const size_t pixels = image.alpha.size();
    rgba.resize(pixels * 4);
    for (size_t i = 0; i < pixels; ++i) {
      rgba[i * 4] = image.rgb[i * 3], rgba[i * 4 + 1] = image.rgb[i * 3 + 1], rgba[i * 4 + 2] = image.rgb[i * 3 + 2];
      rgba[i * 4 + 3] = image.alpha[i];
    }
  }
  const std::vector<uint8_t>& pixels = withAlpha ? rgba : image.rgb;
  int err = spng_set_option(ctx.get(), SPNG_ENCODE_TO_BUFFER, 1);
  if (!err) err = spng_set_option(ctx.get(), SPNG_IMG_COMPRESSION_LEVEL, kPngCompressionLevel);
  if (!err) err = spng_set_option(ctx.get(), SPNG_FILTER_CHOICE, kPngFilterChoice);
  if (!err) err = spng_set_ihdr(ctx.get(), &ihdr);
  if (!err) {
    err = spng_encode_image(ctx.get(), pixels.data(), pixels.size(), SPNG_FMT_PNG,
                            SPNG_ENCODE_FINALIZE);
  }
  if (err) throw Error(what + ": cannot encode PNG: " + SpngText(err));
  size_t size = 0;
  // After a successful call the buffer is ours and must be released with free().
  std::unique_ptr<void, decltype(&std::free)> buffer(spng_get_png_buffer(ctx.get(), &size, &err),
                                                     &std::free);
  if (!buffer || err) throw Error(what + ": cannot encode PNG: " + SpngText(err));
  const auto* bytes = static_cast<const uint8_t*>(buffer.get());
  return std::vector<uint8_t>(bytes, bytes + size);
}

std::vector<uint8_t> EncodePpmChecked(const Image& image, const std::string& what) {
  if (!image.alpha.empty())
    throw Error(what + ": PPM has no alpha channel (an image with a transparent background needs .png)");
  const std::string header =
      "P6\n" + std::to_string(image.width) + " " + std::to_string(image.height) + "\n255\n";
  std::vector<uint8_t> out;
  out.reserve(header.size() + image.rgb.size());
  out.insert(out.end(), header.begin(), header.end());
  out.insert(out.end(), image.rgb.begin(), image.rgb.end());
  return out;
}

// Writes all of `data`, retrying short writes and EINTR; returns 0 or an errno value.
int WriteAll(int fd, const uint8_t* data, size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (n == 0) return EIO;  // would loop forever; a regular file never does this
    data += n;
    size -= size_t(n);
  }
  return 0;
}

std::string TempSuffix() {
  std::random_device rd;
  const uint64_t r = (uint64_t(rd()) << 32) ^ rd();
  char buf[32];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(r));
  return ".tmp-" + std::to_string(::getpid()) + "-" + buf;
}

// Writes `bytes` to `path` through a temporary file in the same directory (rename() is
// only atomic within one file system). Returns 0 or the errno of the first failure; on
// failure the temporary file is gone and `path` is untouched.
int WriteFileAtomically(const std::vector<uint8_t>& bytes, const std::string& path) {
  std::string temp;
  int fd = -1;
  // O_EXCL never reuses someone else's file; a collision of the random name just retries.
  for (int attempt = 0; attempt < 8 && fd < 0; ++attempt) {
    temp = path + TempSuffix();
    fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) return errno;
  }
  if (fd < 0) return EEXIST;

  int err = 0;
  // Keep the permissions of a file we replace (the new file would otherwise get the
  // umask default); best effort, since a failure here does not hurt the image.
  struct stat old {};
  if (::stat(path.c_str(), &old) == 0 && S_ISREG(old.st_mode)) {
    (void)::fchmod(fd, old.st_mode & 07777);
  }
  err = WriteAll(fd, bytes.data(), bytes.size());
  // fsync before rename: otherwise a crash soon after can leave an empty file under the
  // final name on file systems that reorder the rename before the data.
  if (!err && ::fsync(fd) != 0) err = errno;
  // close() can report a deferred write error (NFS, quota), so it is checked too.
  if (::close(fd) != 0 && !err) err = errno;
  if (!err && ::rename(temp.c_str(), path.c_str()) != 0) err = errno;
  if (err) ::unlink(temp.c_str());
  return err;
}

Image DecodePng(const std::vector<uint8_t>& data, const std::string& path) {
  SpngCtx ctx(spng_ctx_new(0));
  if (!ctx) throw Error(path + ": cannot decode PNG: out of memory");
  // Bounds what a hostile or broken file can make us allocate for metadata chunks.
  int err = spng_set_chunk_limits(ctx.get(), 1 << 24, 1 << 26);
  if (!err) err = spng_set_image_limits(ctx.get(), kMaxReadSide, kMaxReadSide);
  if (!err) err = spng_set_png_buffer(ctx.get(), data.data(), data.size());
  spng_ihdr ihdr{};
  if (!err) err = spng_get_ihdr(ctx.get(), &ihdr);
  if (err) throw Error(path + ": not a valid PNG: " + SpngText(err));
  // RGB8 output converts every PNG color type (grey, palette, 16-bit) to 8-bit RGB; a
  // colour type with alpha (grey or RGB) keeps it, in Image's alpha plane.
  const bool withAlpha =
      ihdr.color_type == SPNG_COLOR_TYPE_TRUECOLOR_ALPHA || ihdr.color_type == SPNG_COLOR_TYPE_GRAYSCALE_ALPHA;
  const spng_format format = withAlpha ? SPNG_FMT_RGBA8 : SPNG_FMT_RGB8;
  const size_t channels = withAlpha ? 4 : 3;
  size_t size = 0;
  err = spng_decoded_image_size(ctx.get(), format, &size);
  if (err) throw Error(path + ": cannot decode PNG: " + SpngText(err));
  if (size > kMaxReadBytes) throw Error(path + ": PNG image too large to read");
  Image image;
  image.width = int(ihdr.width);
  image.height = int(ihdr.height);
  const size_t pixels = size_t(image.width) * size_t(image.height);
  if (size != pixels * channels) {
    throw Error(path + ": cannot decode PNG: unexpected decoded size");
  }
  std::vector<uint8_t> decoded(size);
  err = spng_decode_image(ctx.get(), decoded.data(), size, format, 0);
  if (err) throw Error(path + ": cannot decode PNG: " + SpngText(err));
  if (!withAlpha) {
    image.rgb = std::move(decoded);
    return image;
  }
  image.rgb.resize(pixels * 3);
  image.alpha.resize(pixels);
  for (size_t i = 0; i < pixels; ++i) {
    for (int c = 0; c < 3; ++c) image.rgb[i * 3 + c] = decoded[i * 4 + c];
    image.alpha[i] = decoded[i * 4 + 3];
  }
  return image;
}

// Binary PPM (P6) with maxval 255, comments allowed in the header as netpbm allows.
Image DecodePpm(const std::vector<uint8_t>& data, const std::string& path) {
  size_t pos = 2;  // after "P6"
  const auto bad = [&](const std::string& what) { return Error(path + ": bad PPM: " + what); };
  // Reads one decimal header field, skipping whitespace and '#' comments before it.
  const auto field = [&](const char* name) -> uint64_t {
    for (;;) {
      while (pos < data.size() && std::isspace(data[pos])) ++pos;
      if (pos < data.size() && data[pos] == '#') {
        while (pos < data.size() && data[pos] != '\n' && data[pos] != '\r') ++pos;
        continue;
      }
      break;
    }
    if (pos >= data.size() || !std::isdigit(data[pos])) throw bad(std::string("no ") + name);
    uint64_t value = 0;
    while (pos < data.size() && std::isdigit(data[pos])) {
      value = value * 10 + uint64_t(data[pos++] - '0');
      if (value > 0xffffffffu) throw bad(std::string(name) + " too large");
    }
    return value;
  };
  const uint64_t width = field("width");
  const uint64_t height = field("height");
  const uint64_t maxval = field("maxval");
  if (width == 0 || height == 0) throw bad("zero width or height");
  if (width > kMaxReadSide || height > kMaxReadSide) throw bad("image too large to read");
  if (maxval != 255) throw bad("maxval " + std::to_string(maxval) + " (only 255 is supported)");
  // Exactly one whitespace byte separates the header from the pixels.
  if (pos >= data.size() || !std::isspace(data[pos])) throw bad("no pixel data");
  ++pos;
  const size_t size = size_t(width) * size_t(height) * 3;
  if (data.size() - pos < size) {
    throw bad("truncated pixel data (" + std::to_string(data.size() - pos) + " of " +
              std::to_string(size) + " bytes)");
  }
  Image image;
  image.width = int(width);
  image.height = int(height);
  image.rgb.assign(data.begin() + long(pos), data.begin() + long(pos + size));
  return image;
}

}  // namespace

ImageFormat ImageFormatFromPath(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::string lower = ext;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  if (lower == ".png") return ImageFormat::kPng;
  if (lower == ".ppm") return ImageFormat::kPpm;
  throw Error(path + ": unknown image format '" + ext + "' (use .png or .ppm)");
}

std::vector<uint8_t> EncodePng(const Image& image) {
  CheckImage(image, "image");
  return EncodePngChecked(image, "image");
}

std::vector<uint8_t> EncodePpm(const Image& image) {
  CheckImage(image, "image");
  return EncodePpmChecked(image, "image");
}

void WriteImage(const Image& image, const std::string& path) { WriteImage(image, path, ImageFormatFromPath(path)); }

void WriteImage(const Image& image, const std::string& path, ImageFormat format) {
  // Everything that can fail without the file system fails before we create a file.
  CheckImage(image, path);
  const std::vector<uint8_t> bytes =
      format == ImageFormat::kPng ? EncodePngChecked(image, path) : EncodePpmChecked(image, path);
  if (const int err = WriteFileAtomically(bytes, path)) {
    throw Error(path + ": cannot write: " + ErrnoText(err));
  }
}

Image ReadImage(const std::string& path) {
  const std::string bytes = io::ReadWholeFile(path);
  const std::vector<uint8_t> data(bytes.begin(), bytes.end());
  // The content decides, not the extension, so a misnamed file still reads.
  static constexpr uint8_t kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (data.size() >= 8 && std::memcmp(data.data(), kPngSignature, 8) == 0) {
    return DecodePng(data, path);
  }
  if (data.size() >= 2 && data[0] == 'P' && data[1] == '6') return DecodePpm(data, path);
  throw Error(path + ": not a PNG or binary PPM (P6) image");
}

}  // namespace fastshade
