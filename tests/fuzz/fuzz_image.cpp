// libFuzzer harness: the silhouette-image loader (OpenCV decoding, Otsu, the
// largest object, cleaning, the outline). The first byte picks the container's extension and
// the scale; the rest is written to a file, since the loader reads paths. InputError is the
// only acceptable failure.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "gripsim/error.hpp"
#include "gripsim/io/shape_source.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gripsim;
  if (size < 1) return 0;
  static const char* kExt[] = {".png", ".jpg", ".bmp", ".jpeg"};
  static const std::string base = "/tmp/gripsim_fuzz_image_" + std::to_string(::getpid());
  const std::string path = base + kExt[data[0] & 3];
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data + 1, 1, size - 1, f);
    std::fclose(f);
  } else {
    return 0;
  }
  io::ImageScale scale;
  if (data[0] & 4)
    scale.mm_per_px = 0.05 + (data[0] >> 3);
  else
    scale.size_mm = 10 + 10 * (data[0] >> 3);
  try {
    io::LoadNotes notes;
    const Contour c = io::readSilhouetteImage(path, scale, &notes);
    if (c.vertices.size() < 3 || !(c.area_mm2 > 0)) __builtin_trap();
    for (const auto& v : c.vertices)
      if (!std::isfinite(v.x()) || !std::isfinite(v.y())) __builtin_trap();
  } catch (const InputError&) {
  }
  std::remove(path.c_str());
  return 0;
}
