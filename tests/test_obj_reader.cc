// The parallel OBJ reader (src/io/obj_reader.cc, detail::LoadObjParallel) against the OBJ
// path it replaced (detail::LoadObjSerial: the serial precheck, then tinyobjloader or
// assimp): the same mesh, bit for bit, or the same message, on every OBJ of
// tests/data/models, tests/data/bad, bench/models and assimp's test models
// (/usr/share/assimp/models/OBJ, Debian's assimp-testmodels), and on generated files
// for what those do not cover (relative indices across the pieces the file is cut into,
// quads, every index form, CRLF, a byte order mark), on 1 and 2 threads.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "fastshade/error.h"
#include "fastshade/io.h"
#include "fastshade/mesh.h"
#include "io/model_reader.h"
#include "reader_compare.h"
#include "util/parallel.h"

namespace fastshade {
namespace {

namespace fs = std::filesystem;

const std::string kData = FASTSHADE_TEST_DATA;
const std::string kOut = FASTSHADE_TEST_OUT;
const std::string kBenchModels = std::string(FASTSHADE_TEST_DATA) + "/../../bench/models";
const std::string kAssimpModels = "/usr/share/assimp/models/OBJ";

using reader_tests::Attempt;
using reader_tests::ExpectSameMesh;
using reader_tests::Outcome;

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Under a prefix of its own: test_loaders writes files of the same names (the cases of
// reader_compare.h) into the same directory, and CTest may run both at once.
std::string WriteText(const std::string& name, const std::string& text) {
  const std::string path = kOut + "/obj_reader_" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// The OBJ files under `dir`, up to 8 MB each (the 1M-triangle benchmark tori are
// measured, not tested).
std::vector<std::string> ObjFilesUnder(const std::string& dir) {
  std::vector<std::string> files;
  if (!fs::is_directory(dir)) return files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (entry.is_regular_file() && ext == ".obj" && entry.file_size() <= (8u << 20)) {
      files.push_back(entry.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

// LoadModel (the parallel reader where it takes the file) against the serial path, on
// `threads` threads. Returns whether the parallel reader took the file.
bool ExpectSameAsSerial(const std::string& path, int threads, const LoadOptions& options = {}) {
  SCOPED_TRACE(path + " on " + std::to_string(threads) + " threads");
  bool taken = false;
  parallel::WithThreads(threads, [&] {
    std::string text = ReadText(path);
    if (text.starts_with("\xEF\xBB\xBF")) text.erase(0, 3);
    taken = detail::LoadObjParallel(text, options).has_value();
    const Outcome fresh = Attempt([&] { return LoadModel(path, options); });
    const Outcome serial = Attempt([&] { return detail::LoadObjSerial(path, options); });
    EXPECT_EQ(fresh.error, serial.error);
    EXPECT_EQ(fresh.mesh.has_value(), serial.mesh.has_value());
    if (fresh.mesh && serial.mesh) ExpectSameMesh(*fresh.mesh, *serial.mesh, path);
    // A file the parallel reader takes loads without an error.
    if (taken) {
      EXPECT_TRUE(fresh.mesh.has_value());
    }
  });
  return taken;
}

TEST(ObjReader, SameAsTheSerialPathOnEveryModel) {
  std::vector<std::string> files;
  for (const std::string& dir : {kData + "/models", kData + "/bad", kBenchModels, kAssimpModels}) {
    const auto found = ObjFilesUnder(dir);
    files.insert(files.end(), found.begin(), found.end());
  }
  ASSERT_GE(files.size(), 10u);
  size_t taken = 0;
  for (const std::string& path : files) {
    bool took = false;
    for (int threads : {1, 2}) took = ExpectSameAsSerial(path, threads);
    taken += took;
    if (!took) std::printf("left to the serial path: %s\n", path.c_str());
  }
  // The parallel reader is not bypassed: it takes the plain files of the test set and of
  // the benchmarks (bench/models' icospheres and bunny at least).
  EXPECT_GE(taken, 6u) << "of " << files.size();
  std::printf("parallel reader took %zu of %zu OBJ files\n", taken, files.size());
}

TEST(ObjReader, ItTakesThePlainTestModels) {
  for (const char* name : {"cube.obj", "tetra_nonormals.obj", "multi_group.obj"}) {
    const std::string path = kData + "/models/" + name;
    EXPECT_TRUE(detail::LoadObjParallel(ReadText(path), {}).has_value()) << name;
  }
}

// A bumpy grid (non-planar quads, so the split matters; one concave quad) of rows x
// columns quads and triangles, with `form` the corner form: "v", "v/vt", "v//vn",
// "v/vt/vn", or "mixed" (each face another form, all with normals or all without), and
// relative (negative) indices on every other row.
std::string Grid(int rows, int columns, const std::string& form, const std::string& eol = "\n") {
  const bool normals = form == "v//vn" || form == "v/vt/vn" || form == "mixed";
  std::string text = "mtllib grid.mtl" + eol + "o grid" + eol;
  auto num = [](double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6f", x);
    return std::string(buf);
  };
  std::string faces;
  size_t vertices = 0;
  int face = 0;
  for (int j = 0; j <= rows; ++j) {
    for (int i = 0; i <= columns; ++i) {
      const double y = ((i * 7 + j * 3) % 5) / 7.0 + 0.001 * i;
      text += "v " + num(i * 0.37) + " " + num(y) + " " + num(j * 0.41) + eol;
      if (normals) text += "vn " + num(0.1 * (i % 3)) + " 1 " + num(0.05 * (j % 4)) + eol;
      text += "vt " + num(i / double(columns)) + " " + num(j / double(rows)) + eol;
      ++vertices;
    }
    if (j == 0) continue;
    if (j == rows / 2) text += "g second" + eol + "usemtl other" + eol + "s 1" + eol;
    // The quads between the row above and this one, written right after this row so that
    // relative indices reach back across the pieces the reader cuts the file into.
    const bool relative = j % 2 == 1;
    auto id = [&](int i, int jj) -> std::string {
      const long absolute = long(jj) * (columns + 1) + i + 1;
      return std::to_string(relative ? absolute - long(vertices) - 1 : absolute);
    };
    auto corner = [&](int i, int jj) {
      const std::string v = id(i, jj);
      std::string f = form == "mixed" ? std::vector<std::string>{"v//vn", "v/vt/vn"}[face % 2] : form;
      if (f == "v") return v;
      if (f == "v/vt") return v + "/" + v;
      if (f == "v//vn") return v + "//" + v;
      return v + "/" + v + "/" + v;
    };
    for (int i = 0; i < columns; ++i, ++face) {
      if ((i + j) % 3 == 0) {
        text += "f " + corner(i, j - 1) + " " + corner(i, j) + " " + corner(i + 1, j - 1) + eol;
        text += "f " + corner(i + 1, j - 1) + "\t" + corner(i, j) + " " + corner(i + 1, j) + " " + eol;
      } else {
        text +=
            "f " + corner(i, j - 1) + " " + corner(i, j) + " " + corner(i + 1, j) + "  " + corner(i + 1, j - 1) + eol;
      }
    }
  }
  // A concave quad: the dent at its third corner.
  text += "# a dent" + eol + "v 0 3 0" + eol + "v 2 3 0" + eol + "v 1 3 0.25" + eol + "v 1 3 2" + eol;
  if (normals) text += "vn 0 1 0" + eol;
  const std::string n = normals ? "//-1" : "";
  text += "f -4" + n + " -1" + n + " -3" + n + " -2" + n + eol;
  return text;
}

TEST(ObjReader, GeneratedCasesOnOneAndTwoThreads) {
  struct Case {
    std::string name, text;
  };
  std::vector<Case> cases;
  for (const char* form : {"v", "v/vt", "v//vn", "v/vt/vn", "mixed"}) {
    std::string name = form;
    std::replace(name.begin(), name.end(), '/', '_');
    cases.push_back({"grid_" + name + ".obj", Grid(12, 12, form)});
    // Several MB: many pieces, relative indices reaching into the piece before.
    cases.push_back({"big_grid_" + name + ".obj", Grid(150, 150, form)});
    EXPECT_GT(cases.back().text.size(), size_t{3} << 19) << "fewer than 3 pieces";
  }
  cases.push_back({"grid_crlf.obj", Grid(40, 40, "v//vn", "\r\n")});
  cases.push_back({"no_final_newline.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3"});
  cases.push_back({"numbers.obj",
                   "v -0 .5 5.\nv 1e2 -1.5E-2 2.e1\nv 0.1234567890123456789 3 -.25e+1\n"
                   "f 1 2 3\n"});
  // Numbers of every length and form the reader takes, against assimp's parser (which the
  // serial path calls): long fractions (past its 15 digits), exponents, no integer part.
  {
    std::mt19937 random(16);
    std::string text;
    for (int k = 0; k < 3000; ++k) {
      text += "v";
      for (int c = 0; c < 3; ++c) {
        std::string number = random() % 4 == 0 ? "-" : "";
        const unsigned intDigits = random() % 8, fracDigits = random() % 22;
        for (unsigned d = 0; d < intDigits; ++d) number += char('0' + random() % 10);
        if (fracDigits > 0 || intDigits == 0) number += ".";
        for (unsigned d = 0; d < std::max(fracDigits, intDigits == 0 ? 1u : 0u); ++d) {
          number += char('0' + random() % 10);
        }
        if (random() % 5 == 0) {
          number += std::string(random() % 2 ? "e" : "E") +
                    (random() % 2   ? "-"
                     : random() % 2 ? "+"
                                    : "") +
                    std::to_string(random() % 30);
        }
        text += " " + number;
      }
      text += "\n";
    }
    for (int k = 1; k + 2 <= 3000; k += 3) {
      text += "f " + std::to_string(k) + " " + std::to_string(k + 1) + " " + std::to_string(k + 2) + "\n";
    }
    cases.push_back({"random_numbers.obj", text});
  }
  // A page-sized file (the reader maps the file) ending in a digit, read instead, and one
  // ending in a line feed.
  for (const char* tail : {"f 1 2 3", "f 1 2 3\n"}) {
    std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\n#";
    text += std::string(4096 - text.size() - std::strlen(tail) - 1, 'x') + "\n" + tail;
    ASSERT_EQ(text.size(), 4096u);
    cases.push_back({std::strlen(tail) == 7 ? "page_digit.obj" : "page_newline.obj", text});
  }
  for (const Case& c : cases) {
    const std::string path = WriteText(c.name, c.text);
    for (int threads : {1, 2}) {
      EXPECT_TRUE(ExpectSameAsSerial(path, threads)) << c.name << " not taken";
      LoadOptions creased;
      creased.crease_angle_deg = 30.0f;
      ExpectSameAsSerial(path, threads, creased);
    }
  }
}

TEST(ObjReader, ByteOrderMarkIsSkipped) {
  const std::string text = Grid(6, 6, "v//vn");
  const std::string plain = WriteText("bomless.obj", text);
  const std::string bom = WriteText("bom.obj", "\xEF\xBB\xBF" + text);
  ExpectSameMesh(LoadModel(bom), detail::LoadObjSerial(plain), bom);
}

// UTF-16 in either byte order (a Windows editor's "Unicode"; assimp-testmodels has
// OBJ/box_UTF16BE.obj) reads as the same text in UTF-8; cut short, it is refused.
TEST(ObjReader, Utf16IsDecoded) {
  const std::string text = Grid(6, 6, "v//vn") + "# \xC3\xA9t\xC3\xA9\n";  // a non-ASCII comment
  const std::string plain = WriteText("utf8.obj", text);
  std::string le = "\xFF\xFE", be = "\xFE\xFF";
  for (size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    uint32_t unit = c;
    if (c >= 0xC0) unit = (c & 0x1F) << 6 | (static_cast<unsigned char>(text[++i]) & 0x3F);  // the two-byte é
    le += char(unit & 0xFF), le += char(unit >> 8);
    be += char(unit >> 8), be += char(unit & 0xFF);
  }
  const Mesh expected = detail::LoadObjSerial(plain);
  for (const auto& [name, bytes] : {std::pair{"utf16le.obj", le}, std::pair{"utf16be.obj", be}}) {
    const std::string path = WriteText(name, bytes);
    ExpectSameMesh(LoadModel(path), expected, path);
    ExpectSameMesh(detail::LoadObjSerial(path), expected, path);
  }
  const std::string cut = WriteText("utf16_cut.obj", le.substr(0, le.size() - 1));
  const Outcome outcome = Attempt([&] { return LoadModel(cut); });
  EXPECT_FALSE(outcome.mesh);
  EXPECT_THAT(outcome.error, ::testing::HasSubstr("UTF-16 text with an odd number of bytes"));
}

// What the parallel reader leaves to the serial path: the same errors, the same meshes.
TEST(ObjReader, LeavesTheRestToTheSerialPath) {
  using Case = reader_tests::ObjTextCase;
  std::vector<Case> cases(std::begin(reader_tests::kObjCasesHandedOn), std::end(reader_tests::kObjCasesHandedOn));
  cases.insert(cases.end(), {
                                {"comment_after.obj", "v 0 0 0 # origin\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"},
                                {"w.obj", "v 0 0 0 1\nv 1 0 0 2\nv 0 1 0 1\nf 1 2 3\n"},
                                {"nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"},
                                {"lone_cr.obj", "v 0 0 0\rv 1 0 0\nv 0 1 0\nf 1 2 3\n"},
                                {"lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nf 1 2 3\n"},
                                {"relative_too_far.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n"},
                                {"index_zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"},
                                {"out_of_range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"},
                                {"normal_out_of_range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//2\n"},
                                {"texcoord_zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/0 2/1 3/1\n"},
                                {"short_face.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n"},
                                {"short_vertex.obj", "v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n"},
                                {"bad_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n"},
                                {"comma.obj", "v 0,5 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"},
                                {"empty_texcoord.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/ 2/ 3/\n"},
                                {"control.obj", "v 0 0 0\nv 1 0 0\x01\nv 0 1 0\nf 1 2 3\n"},
                                {"no_faces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"},
                            });
  for (const Case& c : cases) {
    const std::string path = WriteText(c.name, c.text);
    EXPECT_FALSE(detail::LoadObjParallel(c.text, {}).has_value()) << c.name;
    for (int threads : {1, 2}) ExpectSameAsSerial(path, threads);
  }
}

// Small random edits of small files (the characters the grammar turns on), each given to
// both paths: the parallel reader must never take a file the serial path reads otherwise
// or refuses.
TEST(ObjReader, MutatedFilesGiveTheSerialPathsOutcome) {
  std::vector<std::string> seeds = {Grid(3, 3, "v"), Grid(3, 3, "v/vt/vn"), Grid(2, 3, "mixed"),
                                    ReadText(kData + "/models/cube.obj")};
  const std::string alphabet = "0123456789-+./ \t\n\r#eEvnftgo\\";
  std::mt19937 random(1616);
  for (int round = 0; round < 400; ++round) {
    std::string text = seeds[static_cast<size_t>(round) % seeds.size()];
    const int edits = 1 + static_cast<int>(random() % 3);
    for (int e = 0; e < edits && !text.empty(); ++e) {
      const size_t at = random() % text.size();
      const char c = alphabet[random() % alphabet.size()];
      switch (random() % 3) {
        case 0:
          text[at] = c;
          break;
        case 1:
          text.insert(text.begin() + static_cast<std::ptrdiff_t>(at), c);
          break;
        default:
          text.erase(at, 1 + random() % 4);
          break;
      }
    }
    const std::string path = WriteText("mutated.obj", text);
    ExpectSameAsSerial(path, 2);
    if (HasFailure()) {
      WriteText("mutated_failure.obj", text);
      FAIL() << "round " << round << ", the file is in " << kOut << "/mutated_failure.obj";
    }
  }
}

TEST(ObjReader, TriangleBudgetIsTheSerialPathsMessage) {
  const std::string path = WriteText("budget.obj", Grid(4, 4, "v"));
  LoadOptions options;
  options.max_triangles = 5;
  EXPECT_FALSE(detail::LoadObjParallel(ReadText(path), options).has_value());
  ExpectSameAsSerial(path, 2, options);
}

}  // namespace
}  // namespace fastshade
