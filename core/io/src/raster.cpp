#include "gripsim/io/raster.hpp"

#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "gripsim/error.hpp"
#include "gripsim/io/files.hpp"
#include "opencv_image.hpp"

namespace gripsim::io {
namespace {

bool consistent(const Image& im) {
  return im.width > 0 && im.height > 0 && im.rgb.size() == std::size_t(im.width) * im.height * 3;
}

}  // namespace

std::vector<std::uint8_t> encodePng(const Image& image, PngCompression compression) {
  std::vector<std::uint8_t> bytes;
  if (!consistent(image)) return bytes;
  std::vector<int> params;
  if (compression == PngCompression::FastRle)
    params = {cv::IMWRITE_PNG_COMPRESSION, 1, cv::IMWRITE_PNG_STRATEGY, cv::IMWRITE_PNG_STRATEGY_RLE};
  try {
    if (!cv::imencode(".png", bgrMatOf(image), bytes, params)) bytes.clear();
  } catch (const cv::Exception&) {
    bytes.clear();
  }
  return bytes;
}

void writePng(const Image& image, const std::string& path, PngCompression compression) {
  if (!consistent(image)) throw InputError(path, "no image to write");
  const std::vector<std::uint8_t> bytes = encodePng(image, compression);
  if (bytes.empty()) throw InputError(path, "PNG encoding failed");
  writeFileAtomic(path, [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  });
}

Image readImage(const std::string& path) {
  std::error_code ec;
  // Checked first: imread would log a warning.
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, "no such image file");
  cv::Mat m;
  try {
    m = cv::imread(path, cv::IMREAD_COLOR);
  } catch (const cv::Exception&) {
    m.release();
  }
  if (m.empty()) throw InputError(path, "cannot read the image");
  return imageOfBgrMat(m);
}

}  // namespace gripsim::io
