// The Utah teapot, tessellated from Martin Newell's bicubic Bezier patches.

#include <cmath>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "fastshade/error.h"
#include "fastshade/io.h"

namespace fastshade {
namespace {

// Newell's 1975 control points (public domain), z up, in his units: the teapot stands on
// z = 0 and its lid knob reaches z = 3.15; the spout points along +x, the handle along -x.
// This is the widely distributed 306-point set (the Crow/Kouhia "teaset" data) with the
// four bottom patches that later versions added; the points are in the published order.
constexpr int kControlPointCount = 306;
constexpr float kControlPoints[kControlPointCount][3] = {
    // Rim.
    {1.4f, 0.0f, 2.4f},
    {1.4f, -0.784f, 2.4f},
    {0.784f, -1.4f, 2.4f},
    {0.0f, -1.4f, 2.4f},
    {1.3375f, 0.0f, 2.53125f},
    {1.3375f, -0.749f, 2.53125f},
    {0.749f, -1.3375f, 2.53125f},
    {0.0f, -1.3375f, 2.53125f},
    {1.4375f, 0.0f, 2.53125f},
    {1.4375f, -0.805f, 2.53125f},
    {0.805f, -1.4375f, 2.53125f},
    {0.0f, -1.4375f, 2.53125f},
    {1.5f, 0.0f, 2.4f},
    {1.5f, -0.84f, 2.4f},
    {0.84f, -1.5f, 2.4f},
    {0.0f, -1.5f, 2.4f},
    {-0.784f, -1.4f, 2.4f},
    {-1.4f, -0.784f, 2.4f},
    {-1.4f, 0.0f, 2.4f},
    {-0.749f, -1.3375f, 2.53125f},
    {-1.3375f, -0.749f, 2.53125f},
    {-1.3375f, 0.0f, 2.53125f},
    {-0.805f, -1.4375f, 2.53125f},
    {-1.4375f, -0.805f, 2.53125f},
    {-1.4375f, 0.0f, 2.53125f},
    {-0.84f, -1.5f, 2.4f},
    {-1.5f, -0.84f, 2.4f},
    {-1.5f, 0.0f, 2.4f},
    {-1.4f, 0.784f, 2.4f},
    {-0.784f, 1.4f, 2.4f},
    {0.0f, 1.4f, 2.4f},
    {-1.3375f, 0.749f, 2.53125f},
    {-0.749f, 1.3375f, 2.53125f},
    {0.0f, 1.3375f, 2.53125f},
    {-1.4375f, 0.805f, 2.53125f},
    {-0.805f, 1.4375f, 2.53125f},
    {0.0f, 1.4375f, 2.53125f},
    {-1.5f, 0.84f, 2.4f},
    {-0.84f, 1.5f, 2.4f},
    {0.0f, 1.5f, 2.4f},
    {0.784f, 1.4f, 2.4f},
    {1.4f, 0.784f, 2.4f},
    {0.749f, 1.3375f, 2.53125f},
    {1.3375f, 0.749f, 2.53125f},
    {0.805f, 1.4375f, 2.53125f},
    {1.4375f, 0.805f, 2.53125f},
    {0.84f, 1.5f, 2.4f},
    {1.5f, 0.84f, 2.4f},
    // Body.
    {1.75f, 0.0f, 1.875f},
    {1.75f, -0.98f, 1.875f},
    {0.98f, -1.75f, 1.875f},
    {0.0f, -1.75f, 1.875f},
    {2.0f, 0.0f, 1.35f},
    {2.0f, -1.12f, 1.35f},
    {1.12f, -2.0f, 1.35f},
    {0.0f, -2.0f, 1.35f},
    {2.0f, 0.0f, 0.9f},
    {2.0f, -1.12f, 0.9f},
    {1.12f, -2.0f, 0.9f},
    {0.0f, -2.0f, 0.9f},
    {-0.98f, -1.75f, 1.875f},
    {-1.75f, -0.98f, 1.875f},
    {-1.75f, 0.0f, 1.875f},
    {-1.12f, -2.0f, 1.35f},
    {-2.0f, -1.12f, 1.35f},
    {-2.0f, 0.0f, 1.35f},
    {-1.12f, -2.0f, 0.9f},
    {-2.0f, -1.12f, 0.9f},
    {-2.0f, 0.0f, 0.9f},
    {-1.75f, 0.98f, 1.875f},
    {-0.98f, 1.75f, 1.875f},
    {0.0f, 1.75f, 1.875f},
    {-2.0f, 1.12f, 1.35f},
    {-1.12f, 2.0f, 1.35f},
    {0.0f, 2.0f, 1.35f},
    {-2.0f, 1.12f, 0.9f},
    {-1.12f, 2.0f, 0.9f},
    {0.0f, 2.0f, 0.9f},
    {0.98f, 1.75f, 1.875f},
    {1.75f, 0.98f, 1.875f},
    {1.12f, 2.0f, 1.35f},
    {2.0f, 1.12f, 1.35f},
    {1.12f, 2.0f, 0.9f},
    {2.0f, 1.12f, 0.9f},
    {2.0f, 0.0f, 0.45f},
    {2.0f, -1.12f, 0.45f},
    {1.12f, -2.0f, 0.45f},
    {0.0f, -2.0f, 0.45f},
    {1.5f, 0.0f, 0.225f},
    {1.5f, -0.84f, 0.225f},
    {0.84f, -1.5f, 0.225f},
    {0.0f, -1.5f, 0.225f},
    {1.5f, 0.0f, 0.15f},
    {1.5f, -0.84f, 0.15f},
    {0.84f, -1.5f, 0.15f},
    {0.0f, -1.5f, 0.15f},
    {-1.12f, -2.0f, 0.45f},
    {-2.0f, -1.12f, 0.45f},
    {-2.0f, 0.0f, 0.45f},
    {-0.84f, -1.5f, 0.225f},
    {-1.5f, -0.84f, 0.225f},
    {-1.5f, 0.0f, 0.225f},
    {-0.84f, -1.5f, 0.15f},
    {-1.5f, -0.84f, 0.15f},
    {-1.5f, 0.0f, 0.15f},
    {-2.0f, 1.12f, 0.45f},
    {-1.12f, 2.0f, 0.45f},
    {0.0f, 2.0f, 0.45f},
    {-1.5f, 0.84f, 0.225f},
    {-0.84f, 1.5f, 0.225f},
    {0.0f, 1.5f, 0.225f},
    {-1.5f, 0.84f, 0.15f},
    {-0.84f, 1.5f, 0.15f},
    {0.0f, 1.5f, 0.15f},
    {1.12f, 2.0f, 0.45f},
    {2.0f, 1.12f, 0.45f},
    {0.84f, 1.5f, 0.225f},
    {1.5f, 0.84f, 0.225f},
    {0.84f, 1.5f, 0.15f},
    {1.5f, 0.84f, 0.15f},
    // Handle.
    {-1.6f, 0.0f, 2.025f},
    {-1.6f, -0.3f, 2.025f},
    {-1.5f, -0.3f, 2.25f},
    {-1.5f, 0.0f, 2.25f},
    {-2.3f, 0.0f, 2.025f},
    {-2.3f, -0.3f, 2.025f},
    {-2.5f, -0.3f, 2.25f},
    {-2.5f, 0.0f, 2.25f},
    {-2.7f, 0.0f, 2.025f},
    {-2.7f, -0.3f, 2.025f},
    {-3.0f, -0.3f, 2.25f},
    {-3.0f, 0.0f, 2.25f},
    {-2.7f, 0.0f, 1.8f},
    {-2.7f, -0.3f, 1.8f},
    {-3.0f, -0.3f, 1.8f},
    {-3.0f, 0.0f, 1.8f},
    {-1.5f, 0.3f, 2.25f},
    {-1.6f, 0.3f, 2.025f},
    {-2.5f, 0.3f, 2.25f},
    {-2.3f, 0.3f, 2.025f},
    {-3.0f, 0.3f, 2.25f},
    {-2.7f, 0.3f, 2.025f},
    {-3.0f, 0.3f, 1.8f},
    {-2.7f, 0.3f, 1.8f},
    {-2.7f, 0.0f, 1.575f},
    {-2.7f, -0.3f, 1.575f},
    {-3.0f, -0.3f, 1.35f},
    {-3.0f, 0.0f, 1.35f},
    {-2.5f, 0.0f, 1.125f},
    {-2.5f, -0.3f, 1.125f},
    {-2.65f, -0.3f, 0.9375f},
    {-2.65f, 0.0f, 0.9375f},
    {-2.0f, -0.3f, 0.9f},
    {-1.9f, -0.3f, 0.6f},
    {-1.9f, 0.0f, 0.6f},
    {-3.0f, 0.3f, 1.35f},
    {-2.7f, 0.3f, 1.575f},
    {-2.65f, 0.3f, 0.9375f},
    {-2.5f, 0.3f, 1.125f},
    {-1.9f, 0.3f, 0.6f},
    {-2.0f, 0.3f, 0.9f},
    // Spout.
    {1.7f, 0.0f, 1.425f},
    {1.7f, -0.66f, 1.425f},
    {1.7f, -0.66f, 0.6f},
    {1.7f, 0.0f, 0.6f},
    {2.6f, 0.0f, 1.425f},
    {2.6f, -0.66f, 1.425f},
    {3.1f, -0.66f, 0.825f},
    {3.1f, 0.0f, 0.825f},
    {2.3f, 0.0f, 2.1f},
    {2.3f, -0.25f, 2.1f},
    {2.4f, -0.25f, 2.025f},
    {2.4f, 0.0f, 2.025f},
    {2.7f, 0.0f, 2.4f},
    {2.7f, -0.25f, 2.4f},
    {3.3f, -0.25f, 2.4f},
    {3.3f, 0.0f, 2.4f},
    {1.7f, 0.66f, 0.6f},
    {1.7f, 0.66f, 1.425f},
    {3.1f, 0.66f, 0.825f},
    {2.6f, 0.66f, 1.425f},
    {2.4f, 0.25f, 2.025f},
    {2.3f, 0.25f, 2.1f},
    {3.3f, 0.25f, 2.4f},
    {2.7f, 0.25f, 2.4f},
    {2.8f, 0.0f, 2.475f},
    {2.8f, -0.25f, 2.475f},
    {3.525f, -0.25f, 2.49375f},
    {3.525f, 0.0f, 2.49375f},
    {2.9f, 0.0f, 2.475f},
    {2.9f, -0.15f, 2.475f},
    {3.45f, -0.15f, 2.5125f},
    {3.45f, 0.0f, 2.5125f},
    {2.8f, 0.0f, 2.4f},
    {2.8f, -0.15f, 2.4f},
    {3.2f, -0.15f, 2.4f},
    {3.2f, 0.0f, 2.4f},
    {3.525f, 0.25f, 2.49375f},
    {2.8f, 0.25f, 2.475f},
    {3.45f, 0.15f, 2.5125f},
    {2.9f, 0.15f, 2.475f},
    {3.2f, 0.15f, 2.4f},
    {2.8f, 0.15f, 2.4f},
    // Lid. Points 205, 206, 216 and 223 (the knob tip nudged by 0.002) are part of the
    // published list but no patch uses them.
    {0.0f, 0.0f, 3.15f},
    {0.0f, -0.002f, 3.15f},
    {0.002f, 0.0f, 3.15f},
    {0.8f, 0.0f, 3.15f},
    {0.8f, -0.45f, 3.15f},
    {0.45f, -0.8f, 3.15f},
    {0.0f, -0.8f, 3.15f},
    {0.0f, 0.0f, 2.85f},
    {0.2f, 0.0f, 2.7f},
    {0.2f, -0.112f, 2.7f},
    {0.112f, -0.2f, 2.7f},
    {0.0f, -0.2f, 2.7f},
    {-0.002f, 0.0f, 3.15f},
    {-0.45f, -0.8f, 3.15f},
    {-0.8f, -0.45f, 3.15f},
    {-0.8f, 0.0f, 3.15f},
    {-0.112f, -0.2f, 2.7f},
    {-0.2f, -0.112f, 2.7f},
    {-0.2f, 0.0f, 2.7f},
    {0.0f, 0.002f, 3.15f},
    {-0.8f, 0.45f, 3.15f},
    {-0.45f, 0.8f, 3.15f},
    {0.0f, 0.8f, 3.15f},
    {-0.2f, 0.112f, 2.7f},
    {-0.112f, 0.2f, 2.7f},
    {0.0f, 0.2f, 2.7f},
    {0.45f, 0.8f, 3.15f},
    {0.8f, 0.45f, 3.15f},
    {0.112f, 0.2f, 2.7f},
    {0.2f, 0.112f, 2.7f},
    {0.4f, 0.0f, 2.55f},
    {0.4f, -0.224f, 2.55f},
    {0.224f, -0.4f, 2.55f},
    {0.0f, -0.4f, 2.55f},
    {1.3f, 0.0f, 2.55f},
    {1.3f, -0.728f, 2.55f},
    {0.728f, -1.3f, 2.55f},
    {0.0f, -1.3f, 2.55f},
    {1.3f, 0.0f, 2.4f},
    {1.3f, -0.728f, 2.4f},
    {0.728f, -1.3f, 2.4f},
    {0.0f, -1.3f, 2.4f},
    {-0.224f, -0.4f, 2.55f},
    {-0.4f, -0.224f, 2.55f},
    {-0.4f, 0.0f, 2.55f},
    {-0.728f, -1.3f, 2.55f},
    {-1.3f, -0.728f, 2.55f},
    {-1.3f, 0.0f, 2.55f},
    {-0.728f, -1.3f, 2.4f},
    {-1.3f, -0.728f, 2.4f},
    {-1.3f, 0.0f, 2.4f},
    {-0.4f, 0.224f, 2.55f},
    {-0.224f, 0.4f, 2.55f},
    {0.0f, 0.4f, 2.55f},
    {-1.3f, 0.728f, 2.55f},
    {-0.728f, 1.3f, 2.55f},
    {0.0f, 1.3f, 2.55f},
    {-1.3f, 0.728f, 2.4f},
    {-0.728f, 1.3f, 2.4f},
    {0.0f, 1.3f, 2.4f},
    {0.224f, 0.4f, 2.55f},
    {0.4f, 0.224f, 2.55f},
    {0.728f, 1.3f, 2.55f},
    {1.3f, 0.728f, 2.55f},
    {0.728f, 1.3f, 2.4f},
    {1.3f, 0.728f, 2.4f},
    // Bottom.
    {0.0f, 0.0f, 0.0f},
    {1.5f, 0.0f, 0.15f},
    {1.5f, 0.84f, 0.15f},
    {0.84f, 1.5f, 0.15f},
    {0.0f, 1.5f, 0.15f},
    {1.5f, 0.0f, 0.075f},
    {1.5f, 0.84f, 0.075f},
    {0.84f, 1.5f, 0.075f},
    {0.0f, 1.5f, 0.075f},
    {1.425f, 0.0f, 0.0f},
    {1.425f, 0.798f, 0.0f},
    {0.798f, 1.425f, 0.0f},
    {0.0f, 1.425f, 0.0f},
    {-0.84f, 1.5f, 0.15f},
    {-1.5f, 0.84f, 0.15f},
    {-1.5f, 0.0f, 0.15f},
    {-0.84f, 1.5f, 0.075f},
    {-1.5f, 0.84f, 0.075f},
    {-1.5f, 0.0f, 0.075f},
    {-0.798f, 1.425f, 0.0f},
    {-1.425f, 0.798f, 0.0f},
    {-1.425f, 0.0f, 0.0f},
    {-1.5f, -0.84f, 0.15f},
    {-0.84f, -1.5f, 0.15f},
    {0.0f, -1.5f, 0.15f},
    {-1.5f, -0.84f, 0.075f},
    {-0.84f, -1.5f, 0.075f},
    {0.0f, -1.5f, 0.075f},
    {-1.425f, -0.798f, 0.0f},
    {-0.798f, -1.425f, 0.0f},
    {0.0f, -1.425f, 0.0f},
    {0.84f, -1.5f, 0.15f},
    {1.5f, -0.84f, 0.15f},
    {0.84f, -1.5f, 0.075f},
    {1.5f, -0.84f, 0.075f},
    {0.798f, -1.425f, 0.0f},
    {1.425f, -0.798f, 0.0f},
};

// The 32 patches as 1-based indices into kControlPoints, as published (so they can be
// checked against the source). Each patch is a 4x4 grid, row-major: entry 4 * r + c is
// row r, column c. Rows run along the patch parameter u, columns along v.
constexpr int kPatchCount = 32;
constexpr uint16_t kPatches[kPatchCount][16] = {
    // Rim.
    {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16},
    {4, 17, 18, 19, 8, 20, 21, 22, 12, 23, 24, 25, 16, 26, 27, 28},
    {19, 29, 30, 31, 22, 32, 33, 34, 25, 35, 36, 37, 28, 38, 39, 40},
    {31, 41, 42, 1, 34, 43, 44, 5, 37, 45, 46, 9, 40, 47, 48, 13},
    // Body.
    {13, 14, 15, 16, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60},
    {16, 26, 27, 28, 52, 61, 62, 63, 56, 64, 65, 66, 60, 67, 68, 69},
    {28, 38, 39, 40, 63, 70, 71, 72, 66, 73, 74, 75, 69, 76, 77, 78},
    {40, 47, 48, 13, 72, 79, 80, 49, 75, 81, 82, 53, 78, 83, 84, 57},
    {57, 58, 59, 60, 85, 86, 87, 88, 89, 90, 91, 92, 93, 94, 95, 96},
    {60, 67, 68, 69, 88, 97, 98, 99, 92, 100, 101, 102, 96, 103, 104, 105},
    {69, 76, 77, 78, 99, 106, 107, 108, 102, 109, 110, 111, 105, 112, 113, 114},
    {78, 83, 84, 57, 108, 115, 116, 85, 111, 117, 118, 89, 114, 119, 120, 93},
    // Handle.
    {121, 122, 123, 124, 125, 126, 127, 128, 129, 130, 131, 132, 133, 134, 135, 136},
    {124, 137, 138, 121, 128, 139, 140, 125, 132, 141, 142, 129, 136, 143, 144, 133},
    {133, 134, 135, 136, 145, 146, 147, 148, 149, 150, 151, 152, 69, 153, 154, 155},
    {136, 143, 144, 133, 148, 156, 157, 145, 152, 158, 159, 149, 155, 160, 161, 69},
    // Spout.
    {162, 163, 164, 165, 166, 167, 168, 169, 170, 171, 172, 173, 174, 175, 176, 177},
    {165, 178, 179, 162, 169, 180, 181, 166, 173, 182, 183, 170, 177, 184, 185, 174},
    {174, 175, 176, 177, 186, 187, 188, 189, 190, 191, 192, 193, 194, 195, 196, 197},
    {177, 184, 185, 174, 189, 198, 199, 186, 193, 200, 201, 190, 197, 202, 203, 194},
    // Lid: the first four are the knob, whose u = 0 edge collapses to the tip.
    {204, 204, 204, 204, 207, 208, 209, 210, 211, 211, 211, 211, 212, 213, 214, 215},
    {204, 204, 204, 204, 210, 217, 218, 219, 211, 211, 211, 211, 215, 220, 221, 222},
    {204, 204, 204, 204, 219, 224, 225, 226, 211, 211, 211, 211, 222, 227, 228, 229},
    {204, 204, 204, 204, 226, 230, 231, 207, 211, 211, 211, 211, 229, 232, 233, 212},
    {212, 213, 214, 215, 234, 235, 236, 237, 238, 239, 240, 241, 242, 243, 244, 245},
    {215, 220, 221, 222, 237, 246, 247, 248, 241, 249, 250, 251, 245, 252, 253, 254},
    {222, 227, 228, 229, 248, 255, 256, 257, 251, 258, 259, 260, 254, 261, 262, 263},
    {229, 232, 233, 212, 257, 264, 265, 234, 260, 266, 267, 238, 263, 268, 269, 242},
    // Bottom: the u = 0 edge collapses to the centre of the base.
    {270, 270, 270, 270, 279, 280, 281, 282, 275, 276, 277, 278, 271, 272, 273, 274},
    {270, 270, 270, 270, 282, 289, 290, 291, 278, 286, 287, 288, 274, 283, 284, 285},
    {270, 270, 270, 270, 291, 298, 299, 300, 288, 295, 296, 297, 285, 292, 293, 294},
    {270, 270, 270, 270, 300, 305, 306, 279, 297, 303, 304, 275, 294, 301, 302, 271},
};

constexpr int kMaxSegments = 256;

// Evaluation runs in double so that the analytic derivatives stay accurate next to the
// collapsed edges, where they are tiny; only the results are rounded to float.
struct DVec3 {
  double x = 0, y = 0, z = 0;
};
DVec3 operator+(DVec3 a, DVec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
DVec3 operator*(double s, DVec3 a) { return {s * a.x, s * a.y, s * a.z}; }
DVec3 Cross(DVec3 a, DVec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
double Length(DVec3 a) { return std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z); }

// Cubic Bernstein polynomials at t and their derivatives.
struct Basis {
  double b[4];
  double db[4];
};
Basis CubicBernstein(double t) {
  const double s = 1.0 - t;
  return {{s * s * s, 3.0 * t * s * s, 3.0 * t * t * s, t * t * t},
          {-3.0 * s * s, 3.0 * s * s - 6.0 * t * s, 6.0 * t * s - 3.0 * t * t, 3.0 * t * t}};
}

struct SurfacePoint {
  DVec3 position;
  DVec3 du;   // dP/du
  DVec3 dv;   // dP/dv
  DVec3 duv;  // d2P/du dv, for the normal limit on a collapsed edge
};

struct Patch {
  DVec3 p[4][4];  // [row = u][column = v]
};

Patch LoadPatch(int index) {
  Patch patch;
  for (int k = 0; k < 16; ++k) {
    const float* c = kControlPoints[kPatches[index][k] - 1];
    patch.p[k / 4][k % 4] = {c[0], c[1], c[2]};
  }
  return patch;
}

SurfacePoint EvaluatePatch(const Patch& patch, double u, double v) {
  const Basis bu = CubicBernstein(u);
  const Basis bv = CubicBernstein(v);
  SurfacePoint s;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      const DVec3 p = patch.p[i][j];
      s.position = s.position + (bu.b[i] * bv.b[j]) * p;
      s.du = s.du + (bu.db[i] * bv.b[j]) * p;
      s.dv = s.dv + (bu.b[i] * bv.db[j]) * p;
      s.duv = s.duv + (bu.db[i] * bv.db[j]) * p;
    }
  }
  return s;
}

// Which patch edges collapse to a single point (all four control points equal). Along
// such an edge one tangent vanishes, so cross(dP/du, dP/dv) is zero there, and its
// triangles next to the edge would have zero area.
struct CollapsedEdges {
  bool u0 = false, u1 = false, v0 = false, v1 = false;
};

bool SamePoint(const DVec3& a, const DVec3& b) { return a.x == b.x && a.y == b.y && a.z == b.z; }

CollapsedEdges FindCollapsedEdges(const Patch& patch) {
  auto row_collapsed = [&](int r) {
    return SamePoint(patch.p[r][0], patch.p[r][1]) && SamePoint(patch.p[r][0], patch.p[r][2]) &&
           SamePoint(patch.p[r][0], patch.p[r][3]);
  };
  auto column_collapsed = [&](int c) {
    return SamePoint(patch.p[0][c], patch.p[1][c]) && SamePoint(patch.p[0][c], patch.p[2][c]) &&
           SamePoint(patch.p[0][c], patch.p[3][c]);
  };
  return {row_collapsed(0), row_collapsed(3), column_collapsed(0), column_collapsed(3)};
}

// The outward unit normal at (u, v), still z up. With the published patch orientation
// cross(dP/dv, dP/du) points out of the teapot (rows run from top to bottom of the body
// while columns turn clockwise seen from above).
DVec3 OutwardNormal(const Patch& patch, double u, double v) {
  constexpr double kTiny = 1e-12;
  const SurfacePoint s = EvaluatePatch(patch, u, v);
  DVec3 n = Cross(s.dv, s.du);
  if (Length(n) <= kTiny) {
    // On a collapsed edge the vanishing tangent grows linearly going into the patch
    // (dP/dv ~ h * d2P/dudv at distance h from a collapsed u edge), so the normal is the
    // limit of the cross product with the mixed derivative, signed by that direction.
    const double into_u = u < 0.5 ? 1.0 : -1.0;
    const double into_v = v < 0.5 ? 1.0 : -1.0;
    n = Length(s.dv) <= Length(s.du) ? Cross(into_u * s.duv, s.du) : Cross(s.dv, into_v * s.duv);
    // Where both tangents vanish (a patch corner where two edges collapse; the teapot has
    // none) step a little into the patch instead.
    for (double h = 1e-4; Length(n) <= kTiny && h < 0.1; h *= 10.0) {
      const SurfacePoint inside = EvaluatePatch(patch, u + into_u * h, v + into_v * h);
      n = Cross(inside.dv, inside.du);
    }
    if (Length(n) <= kTiny) {
      // Last resort, never reached with Newell's data: the vertical axis, pointing away
      // from the teapot's middle height.
      n = {0.0, 0.0, s.position.z > 1.5 ? 1.0 : -1.0};
    }
  }
  return (1.0 / Length(n)) * n;
}

// Newell's data is z up; the renderer's object space is y up. (x, y, z) -> (x, z, -y) is
// a rotation (determinant +1), so the winding and handedness survive, the spout still
// points along +x and the base stays on the ground plane y = 0.
Vec3 ToYUp(DVec3 p) {
  return {static_cast<float>(p.x), static_cast<float>(p.z), static_cast<float>(-p.y)};
}

// Merges vertices on patch boundaries: neighbouring patches evaluate their shared edge
// to the same points (up to rounding), and sharing one vertex there keeps the seam free of
// cracks. Vertices at the same place whose normals differ stay separate but take the same
// position, so the seam stays closed there too.
class SeamWelder {
 public:
  explicit SeamWelder(Mesh& mesh) : mesh_(mesh) {}

  uint32_t Add(Vec3 position, Vec3 normal) {
    const int64_t cx = Cell(position.x), cy = Cell(position.y), cz = Cell(position.z);
    for (int64_t dx = -1; dx <= 1; ++dx) {
      for (int64_t dy = -1; dy <= 1; ++dy) {
        for (int64_t dz = -1; dz <= 1; ++dz) {
          auto it = cells_.find(Key(cx + dx, cy + dy, cz + dz));
          if (it == cells_.end()) continue;
          for (uint32_t index : it->second) {
            const Vec3 other = mesh_.positions[index];
            if (Length(other - position) > kWeldDistance) continue;
            if (Dot(mesh_.normals[index], normal) >= kSameNormalCos) return index;
            position = other;
          }
        }
      }
    }
    const uint32_t index = static_cast<uint32_t>(mesh_.positions.size());
    mesh_.positions.push_back(position);
    mesh_.normals.push_back(normal);
    cells_[Key(Cell(position.x), Cell(position.y), Cell(position.z))].push_back(index);
    return index;
  }

 private:
  // Far below the distance between distinct boundary vertices (about 1e-3 at 256
  // segments, along the spout tip) and far above float rounding of coordinates of size ~3.
  static constexpr float kWeldDistance = 1e-5f;
  static constexpr float kSameNormalCos = 0.9999f;  // within about 0.8 degrees

  static int64_t Cell(float c) { return static_cast<int64_t>(std::floor(c / kWeldDistance)); }
  static uint64_t Key(int64_t x, int64_t y, int64_t z) {
    // Coordinates stay within +-4 units = +-4e5 cells, so 21 bits per axis are plenty.
    constexpr int64_t kBias = int64_t{1} << 20;
    return (static_cast<uint64_t>(x + kBias) << 42) | (static_cast<uint64_t>(y + kBias) << 21) |
           static_cast<uint64_t>(z + kBias);
  }

  Mesh& mesh_;
  std::unordered_map<uint64_t, std::vector<uint32_t>> cells_;
};

// Appends one patch as a (segments + 1)^2 grid of vertices and segments^2 quads, two
// counter-clockwise (seen from outside) triangles each, less the zero-area triangles along
// collapsed edges.
void TessellatePatch(const Patch& patch, int segments, SeamWelder& welder, Mesh& mesh) {
  const int n = segments + 1;
  std::vector<uint32_t> grid(static_cast<size_t>(n) * n);
  for (int i = 0; i <= segments; ++i) {
    for (int j = 0; j <= segments; ++j) {
      const double u = static_cast<double>(i) / segments;
      const double v = static_cast<double>(j) / segments;
      const Vec3 position = ToYUp(EvaluatePatch(patch, u, v).position);
      const Vec3 normal = Normalize(ToYUp(OutwardNormal(patch, u, v)));
      const bool on_boundary = i == 0 || j == 0 || i == segments || j == segments;
      uint32_t index;
      if (on_boundary) {
        index = welder.Add(position, normal);
      } else {
        index = static_cast<uint32_t>(mesh.positions.size());
        mesh.positions.push_back(position);
        mesh.normals.push_back(normal);
      }
      grid[static_cast<size_t>(i) * n + j] = index;
    }
  }

  const CollapsedEdges collapsed = FindCollapsedEdges(patch);
  auto add_triangle = [&](uint32_t a, uint32_t b, uint32_t c) {
    mesh.indices.insert(mesh.indices.end(), {a, b, c});
  };
  for (int i = 0; i < segments; ++i) {
    for (int j = 0; j < segments; ++j) {
      // Quad corners in parameter space: a = (u_i, v_j), b = (u_i, v_j+1),
      // c = (u_i+1, v_j+1), d = (u_i+1, v_j). (b - a) x (d - a) ~ dP/dv x dP/du, which
      // points outward, so a, b, c and a, c, d wind counter-clockwise seen from outside.
      const uint32_t a = grid[static_cast<size_t>(i) * n + j];
      const uint32_t b = grid[static_cast<size_t>(i) * n + j + 1];
      const uint32_t c = grid[static_cast<size_t>(i + 1) * n + j + 1];
      const uint32_t d = grid[static_cast<size_t>(i + 1) * n + j];
      // a-b lies on the u0 edge, c-d on u1, a-d on v0, b-c on v1: a triangle with two
      // corners on a collapsed edge has zero area.
      const bool abc_degenerate = (i == 0 && collapsed.u0) || (j + 1 == segments && collapsed.v1);
      const bool acd_degenerate = (i + 1 == segments && collapsed.u1) || (j == 0 && collapsed.v0);
      if (!abc_degenerate) add_triangle(a, b, c);
      if (!acd_degenerate) add_triangle(a, c, d);
    }
  }
}

}  // namespace

Mesh BuildTeapotMesh(int segments) {
  if (segments < 1 || segments > kMaxSegments) {
    throw Error("teapot: segments must be in 1.." + std::to_string(kMaxSegments) + ", got " +
                std::to_string(segments));
  }
  Mesh mesh;
  const size_t grid_vertices = static_cast<size_t>(segments + 1) * (segments + 1);
  mesh.positions.reserve(kPatchCount * grid_vertices);
  mesh.normals.reserve(kPatchCount * grid_vertices);
  mesh.indices.reserve(static_cast<size_t>(kPatchCount) * segments * segments * 6);
  SeamWelder welder(mesh);
  for (int p = 0; p < kPatchCount; ++p) {
    TessellatePatch(LoadPatch(p), segments, welder, mesh);
  }
  return mesh;
}

}  // namespace fastshade
