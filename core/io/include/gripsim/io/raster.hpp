// The one image type of the tools (2D figures, rendered snapshots, contact sheets) and its PNG
// files. OpenCV stays inside core/io: callers see plain 8-bit pixels.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace gripsim::io {

// 8-bit colour image, rows top to bottom, 3 bytes per pixel in R, G, B order.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // width * height * 3
  bool empty() const { return rgb.empty(); }
};

// The same pixels either way; the settings change the PNG's bytes and the time to encode.
enum class PngCompression {
  Default,  // OpenCV's defaults: the 2D figures
  FastRle,  // zlib level 1 with run-length matching, the fastest measured on flat-coloured renders (results/bench)
};

// PNG bytes of an image; empty when the image is empty or inconsistent or cannot be encoded.
std::vector<std::uint8_t> encodePng(const Image& image, PngCompression compression = PngCompression::Default);
// Writes a PNG atomically (writeFileAtomic); InputError naming the file when it cannot.
void writePng(const Image& image, const std::string& path, PngCompression compression = PngCompression::Default);
// Reads a PNG (or any image OpenCV decodes) as RGB; InputError naming the file when it cannot.
Image readImage(const std::string& path);

}  // namespace gripsim::io
