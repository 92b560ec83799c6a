// Image encoding, atomic writes and reading (src/io/image_io.cc).

#include <gtest/gtest.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "fastshade/error.h"
#include "fastshade/image.h"

namespace fastshade {
namespace {

namespace fs = std::filesystem;

// A pattern that uses every byte value in every channel, so a round trip that loses or
// reorders anything shows.
Image TestImage(int w, int h) {
  Image image(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      uint8_t* p = image.Pixel(x, y);
      p[0] = uint8_t(x * 7 + y * 13);
      p[1] = uint8_t(x * y + 31);
      p[2] = uint8_t((x ^ y) * 5);
    }
  }
  return image;
}

std::string ErrorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

std::vector<uint8_t> ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

void WriteBytes(const fs::path& path, const std::vector<uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

void WriteText(const fs::path& path, const std::string& text) {
  WriteBytes(path, std::vector<uint8_t>(text.begin(), text.end()));
}

std::vector<std::string> DirEntries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

// Hand-made PNG writer (stored deflate blocks, no compression) so the reader is checked
// against files libspng did not write, in the color types WriteImage never produces.
uint32_t Crc32(const uint8_t* data, size_t size, uint32_t crc = 0) {
  crc = ~crc;
  for (size_t i = 0; i < size; ++i) {
    crc ^= data[i];
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

void PutBe32(std::vector<uint8_t>& out, uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(uint8_t(v >> s));
}

void PutChunk(std::vector<uint8_t>& out, const char* type, const std::vector<uint8_t>& data) {
  PutBe32(out, uint32_t(data.size()));
  std::vector<uint8_t> body(type, type + 4);
  body.insert(body.end(), data.begin(), data.end());
  out.insert(out.end(), body.begin(), body.end());
  PutBe32(out, Crc32(body.data(), body.size()));
}

// color_type 0 = grey, 2 = RGB, 4 = grey+alpha, 6 = RGBA; 8-bit; rows unfiltered.
std::vector<uint8_t> HandMadePng(int w, int h, int color_type, const std::vector<uint8_t>& px) {
  const int channels = color_type == 0 ? 1 : color_type == 2 ? 3 : color_type == 4 ? 2 : 4;
  std::vector<uint8_t> raw;
  for (int y = 0; y < h; ++y) {
    raw.push_back(0);  // filter type none
    raw.insert(raw.end(), px.begin() + y * w * channels, px.begin() + (y + 1) * w * channels);
  }
  std::vector<uint8_t> z = {0x78, 0x01};
  for (size_t pos = 0; pos < raw.size();) {
    const size_t n = std::min<size_t>(65535, raw.size() - pos);
    z.push_back(pos + n == raw.size() ? 1 : 0);
    z.push_back(uint8_t(n));
    z.push_back(uint8_t(n >> 8));
    z.push_back(uint8_t(~n));
    z.push_back(uint8_t(~n >> 8));
    z.insert(z.end(), raw.begin() + long(pos), raw.begin() + long(pos + n));
    pos += n;
  }
  uint32_t a = 1, b = 0;
  for (uint8_t c : raw) {
    a = (a + c) % 65521;
    b = (b + a) % 65521;
  }
  PutBe32(z, (b << 16) | a);
  std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::vector<uint8_t> ihdr;
  PutBe32(ihdr, uint32_t(w));
  PutBe32(ihdr, uint32_t(h));
  ihdr.insert(ihdr.end(), {8, uint8_t(color_type), 0, 0, 0});
  PutChunk(png, "IHDR", ihdr);
  PutChunk(png, "IDAT", z);
  PutChunk(png, "IEND", {});
  return png;
}

class ImageIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string templ = (fs::temp_directory_path() / "fastshade-image-io-XXXXXX").string();
    ASSERT_NE(::mkdtemp(templ.data()), nullptr);
    dir_ = templ;
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add, ec);
    for (const auto& e : fs::recursive_directory_iterator(dir_, ec)) {
      if (e.is_directory())
        fs::permissions(e.path(), fs::perms::owner_all, fs::perm_options::add, ec);
    }
    fs::remove_all(dir_, ec);
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

TEST(ImageFormatFromPath, KnownExtensionsAnyCase) {
  EXPECT_EQ(ImageFormatFromPath("out.png"), ImageFormat::kPng);
  EXPECT_EQ(ImageFormatFromPath("dir/OUT.PNG"), ImageFormat::kPng);
  EXPECT_EQ(ImageFormatFromPath("a.b.PnG"), ImageFormat::kPng);
  EXPECT_EQ(ImageFormatFromPath("out.ppm"), ImageFormat::kPpm);
  EXPECT_EQ(ImageFormatFromPath("/tmp/x.PPM"), ImageFormat::kPpm);
}

TEST(ImageFormatFromPath, UnknownExtensionNamesPathAndExtension) {
  EXPECT_EQ(ErrorOf([] { ImageFormatFromPath("out.jpg"); }),
            "out.jpg: unknown image format '.jpg' (use .png or .ppm)");
  EXPECT_EQ(ErrorOf([] { ImageFormatFromPath("render.PNG.bak"); }),
            "render.PNG.bak: unknown image format '.bak' (use .png or .ppm)");
  EXPECT_EQ(ErrorOf([] { ImageFormatFromPath("noext"); }),
            "noext: unknown image format '' (use .png or .ppm)");
  // Only the file name counts, not a directory that happens to end in .png.
  EXPECT_EQ(ErrorOf([] { ImageFormatFromPath("shots.png/frame"); }),
            "shots.png/frame: unknown image format '' (use .png or .ppm)");
}

TEST(Encode, PpmIsBinaryP6) {
  const Image image = TestImage(3, 2);
  const std::vector<uint8_t> bytes = EncodePpm(image);
  const std::string header = "P6\n3 2\n255\n";
  ASSERT_EQ(bytes.size(), header.size() + 18);
  EXPECT_EQ(std::string(bytes.begin(), bytes.begin() + long(header.size())), header);
  EXPECT_TRUE(std::equal(image.rgb.begin(), image.rgb.end(), bytes.begin() + long(header.size())));
}

TEST(Encode, PngHasSignatureAndIhdr) {
  const std::vector<uint8_t> bytes = EncodePng(TestImage(5, 4));
  ASSERT_GT(bytes.size(), 33u);
  const uint8_t signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  EXPECT_EQ(std::memcmp(bytes.data(), signature, 8), 0);
  EXPECT_EQ(std::memcmp(bytes.data() + 12, "IHDR", 4), 0);
  EXPECT_EQ(bytes[19], 5);  // width, big endian
  EXPECT_EQ(bytes[23], 4);  // height
  EXPECT_EQ(bytes[24], 8);  // bit depth
  EXPECT_EQ(bytes[25], 2);  // truecolor RGB
}

TEST(Encode, RejectsInconsistentImages) {
  Image empty;
  EXPECT_THROW(EncodePng(empty), Error);
  EXPECT_THROW(EncodePpm(empty), Error);
  Image short_buffer(4, 4);
  short_buffer.rgb.pop_back();
  EXPECT_THROW(EncodePng(short_buffer), Error);
  EXPECT_THROW(EncodePpm(short_buffer), Error);
  Image negative;
  negative.width = -2;
  negative.height = 3;
  EXPECT_THROW(EncodePng(negative), Error);
}

TEST_F(ImageIoTest, PngRoundTripIsByteExact) {
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{1, 1}, {17, 5}, {256, 300}}) {
    const Image image = TestImage(w, h);
    const std::string path = Path("round.png");
    WriteImage(image, path);
    const Image back = ReadImage(path);
    EXPECT_EQ(back.width, w);
    EXPECT_EQ(back.height, h);
    EXPECT_EQ(back.rgb, image.rgb) << w << "x" << h;
    EXPECT_EQ(ReadBytes(path), EncodePng(image));
  }
}

TEST_F(ImageIoTest, PpmRoundTripIsByteExact) {
  const Image image = TestImage(33, 7);
  const std::string path = Path("round.ppm");
  WriteImage(image, path);
  EXPECT_EQ(ReadBytes(path), EncodePpm(image));
  const Image back = ReadImage(path);
  EXPECT_EQ(back.width, 33);
  EXPECT_EQ(back.height, 7);
  EXPECT_EQ(back.rgb, image.rgb);
}

TEST_F(ImageIoTest, UpperCaseExtensionWritesThatFormat) {
  const Image image = TestImage(4, 4);
  WriteImage(image, Path("A.PNG"));
  WriteImage(image, Path("B.PPM"));
  EXPECT_EQ(ReadBytes(Path("A.PNG")), EncodePng(image));
  EXPECT_EQ(ReadBytes(Path("B.PPM")), EncodePpm(image));
}

TEST_F(ImageIoTest, ReadsPpmWithHeaderComments) {
  std::string text = "P6\n# made by hand\n2 1 # two pixels\n255\n";
  text += std::string("\x01\x02\x03\xfd\xfe\xff", 6);
  WriteText(Path("c.ppm"), text);
  const Image image = ReadImage(Path("c.ppm"));
  EXPECT_EQ(image.width, 2);
  EXPECT_EQ(image.height, 1);
  EXPECT_EQ(image.rgb, (std::vector<uint8_t>{1, 2, 3, 253, 254, 255}));
}

// An image with an alpha plane is an RGBA PNG and reads back exactly; PPM has no alpha,
// so it is refused before any file is made; a plane of the wrong size is refused.
TEST_F(ImageIoTest, AlphaPlaneRoundTripsThroughPng) {
  Image image = TestImage(19, 6);
  image.alpha.resize(19 * 6);
  for (size_t i = 0; i < image.alpha.size(); ++i) image.alpha[i] = uint8_t(i * 37);
  WriteImage(image, Path("alpha.png"));
  const Image back = ReadImage(Path("alpha.png"));
  EXPECT_EQ(back.rgb, image.rgb);
  EXPECT_EQ(back.alpha, image.alpha);
  EXPECT_EQ(ReadBytes(Path("alpha.png"))[25], 6);  // IHDR colour type: truecolour with alpha
  EXPECT_THROW(WriteImage(image, Path("alpha.ppm")), Error);
  EXPECT_FALSE(std::filesystem::exists(Path("alpha.ppm")));
  EXPECT_THROW(EncodePpm(image), Error);
  image.alpha.pop_back();
  EXPECT_THROW(EncodePng(image), Error);
  WriteImage(TestImage(2, 2), Path("opaque.png"));  // no plane: an RGB PNG, read back without one
  EXPECT_TRUE(ReadImage(Path("opaque.png")).alpha.empty());
}

TEST_F(ImageIoTest, ReadsGreyAndAlphaPngsAsRgbAndAlpha) {
  WriteBytes(Path("grey.png"), HandMadePng(2, 2, 0, {0, 100, 200, 255}));
  Image grey = ReadImage(Path("grey.png"));
  EXPECT_EQ(grey.width, 2);
  EXPECT_EQ(grey.height, 2);
  EXPECT_EQ(grey.rgb, (std::vector<uint8_t>{0, 0, 0, 100, 100, 100, 200, 200, 200, 255, 255, 255}));

  WriteBytes(Path("rgba.png"), HandMadePng(2, 1, 6, {10, 20, 30, 0, 40, 50, 60, 255}));
  Image rgba = ReadImage(Path("rgba.png"));
  EXPECT_EQ(rgba.rgb, (std::vector<uint8_t>{10, 20, 30, 40, 50, 60}));
  EXPECT_EQ(rgba.alpha, (std::vector<uint8_t>{0, 255}));

  WriteBytes(Path("ga.png"), HandMadePng(1, 2, 4, {7, 128, 9, 0}));
  Image ga = ReadImage(Path("ga.png"));
  EXPECT_EQ(ga.rgb, (std::vector<uint8_t>{7, 7, 7, 9, 9, 9}));
  EXPECT_EQ(ga.alpha, (std::vector<uint8_t>{128, 0}));

  WriteBytes(Path("rgb.png"), HandMadePng(1, 1, 2, {1, 2, 3}));
  EXPECT_EQ(ReadImage(Path("rgb.png")).rgb, (std::vector<uint8_t>{1, 2, 3}));
}

TEST_F(ImageIoTest, ReadErrorsNameTheFile) {
  const std::string missing = Path("missing.png");
  EXPECT_EQ(ErrorOf([&] { ReadImage(missing); }), missing + ": no such file");

  WriteText(Path("junk.png"), "this is not an image");
  EXPECT_EQ(ErrorOf([&] { ReadImage(Path("junk.png")); }).rfind(Path("junk.png") + ": ", 0), 0u);

  std::vector<uint8_t> png = EncodePng(TestImage(40, 40));
  png.resize(png.size() / 2);
  WriteBytes(Path("cut.png"), png);
  EXPECT_EQ(ErrorOf([&] { ReadImage(Path("cut.png")); }).rfind(Path("cut.png") + ": ", 0), 0u);

  WriteText(Path("cut.ppm"), "P6\n4 4\n255\nabc");
  EXPECT_EQ(ErrorOf([&] { ReadImage(Path("cut.ppm")); }).rfind(Path("cut.ppm") + ": ", 0), 0u);

  WriteText(Path("deep.ppm"), "P6\n1 1\n65535\n123456");
  const std::string deep = ErrorOf([&] { ReadImage(Path("deep.ppm")); });
  EXPECT_EQ(deep.rfind(Path("deep.ppm") + ": ", 0), 0u);
  EXPECT_NE(deep.find("maxval"), std::string::npos) << deep;

  WriteText(Path("ascii.ppm"), "P3\n1 1\n255\n1 2 3\n");
  EXPECT_EQ(ErrorOf([&] { ReadImage(Path("ascii.ppm")); }).rfind(Path("ascii.ppm") + ": ", 0), 0u);

  EXPECT_EQ(ErrorOf([&] { ReadImage(dir_.string()); }).rfind(dir_.string() + ": ", 0), 0u);
}

TEST_F(ImageIoTest, ReplacesAnExistingFileAndKeepsItsMode) {
  const std::string path = Path("out.png");
  WriteText(path, "old contents");
  ASSERT_EQ(::chmod(path.c_str(), 0640), 0);
  const Image image = TestImage(8, 8);
  WriteImage(image, path);
  EXPECT_EQ(ReadImage(path).rgb, image.rgb);
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u);
  EXPECT_EQ(DirEntries(dir_), std::vector<std::string>{"out.png"});
}

TEST_F(ImageIoTest, MissingDirectoryThrowsAndLeavesNothing) {
  const std::string path = Path("no/such/dir/out.png");
  EXPECT_EQ(ErrorOf([&] { WriteImage(TestImage(2, 2), path); }),
            path + ": cannot write: " + std::strerror(ENOENT));
  EXPECT_TRUE(DirEntries(dir_).empty());
}

TEST_F(ImageIoTest, ParentIsAFileThrows) {
  WriteText(Path("file"), "x");
  const std::string path = Path("file/out.ppm");
  EXPECT_EQ(ErrorOf([&] { WriteImage(TestImage(2, 2), path); }),
            path + ": cannot write: " + std::strerror(ENOTDIR));
  EXPECT_EQ(DirEntries(dir_), std::vector<std::string>{"file"});
}

TEST_F(ImageIoTest, UnwritableDirectoryThrowsAndLeavesNoFile) {
  const fs::path locked = dir_ / "locked";
  fs::create_directory(locked);
  ASSERT_EQ(::chmod(locked.c_str(), 0555), 0);
  if (::access(locked.c_str(), W_OK) == 0) {
    GTEST_SKIP() << "running with privileges that ignore directory permissions (root)";
  }
  const std::string path = (locked / "out.png").string();
  EXPECT_EQ(ErrorOf([&] { WriteImage(TestImage(2, 2), path); }),
            path + ": cannot write: " + std::strerror(EACCES));
  EXPECT_TRUE(DirEntries(locked).empty());
}

// A target that cannot be replaced (a directory) fails at rename(): the temporary file,
// already written by then, must be removed again.
TEST_F(ImageIoTest, FailedRenameRemovesTheTemporaryFile) {
  fs::create_directory(dir_ / "taken.png");
  const std::string path = Path("taken.png");
  const std::string message = ErrorOf([&] { WriteImage(TestImage(3, 3), path); });
  EXPECT_EQ(message.rfind(path + ": cannot write: ", 0), 0u) << message;
  EXPECT_EQ(DirEntries(dir_), std::vector<std::string>{"taken.png"});
  EXPECT_TRUE(fs::is_directory(path));
}

// A write that fails half way (here: over the file size limit, which also binds root)
// leaves the old file as it was and no temporary file behind.
TEST_F(ImageIoTest, FailedWriteKeepsTheOldFile) {
  const std::string path = Path("keep.ppm");
  WriteText(path, "old contents");
  rlimit old_limit{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old_limit), 0);
  void (*old_handler)(int) = ::signal(SIGXFSZ, SIG_IGN);  // get EFBIG instead of a signal
  rlimit small = old_limit;
  small.rlim_cur = 1000;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  const std::string message = ErrorOf([&] { WriteImage(TestImage(100, 100), path); });
  ::setrlimit(RLIMIT_FSIZE, &old_limit);
  ::signal(SIGXFSZ, old_handler);
  EXPECT_EQ(message, path + ": cannot write: " + std::strerror(EFBIG));
  const std::vector<uint8_t> kept = ReadBytes(path);
  EXPECT_EQ(std::string(kept.begin(), kept.end()), "old contents");
  EXPECT_EQ(DirEntries(dir_), std::vector<std::string>{"keep.ppm"});
}

TEST_F(ImageIoTest, InvalidImageOrFormatWritesNothing) {
  Image bad(4, 4);
  bad.rgb.resize(5);
  const std::string message = ErrorOf([&] { WriteImage(bad, Path("bad.png")); });
  EXPECT_EQ(message.rfind(Path("bad.png") + ": ", 0), 0u) << message;
  EXPECT_EQ(ErrorOf([&] { WriteImage(TestImage(2, 2), Path("x.bmp")); }),
            Path("x.bmp") + ": unknown image format '.bmp' (use .png or .ppm)");
  EXPECT_TRUE(DirEntries(dir_).empty());
}

}  // namespace
}  // namespace fastshade
