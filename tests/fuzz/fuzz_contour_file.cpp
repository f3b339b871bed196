// libFuzzer harness: the contour-file reader, and the whole ranking of any outline
// it accepts. The contract: InputError or a valid contour that ranks; anything else (a
// sanitizer report, another exception, a broken invariant) is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "gripsim/error.hpp"
#include "gripsim/io/shape_source.hpp"
#include "gripsim/ranking.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gripsim;
  Contour c;
  try {
    c = io::parseContourText(std::string(reinterpret_cast<const char*>(data), size), "fuzz.txt");
  } catch (const InputError&) {
    return 0;
  }
  // What makeContour promises about an accepted outline.
  if (c.vertices.size() < 3 || !(c.area_mm2 > 0) || !std::isfinite(c.perimeter_mm)) __builtin_trap();
  for (const auto& v : c.vertices)
    if (!std::isfinite(v.x()) || !std::isfinite(v.y())) __builtin_trap();
  // Ranking is the expensive part: keep inputs small enough for many executions a second.
  // Its cost grows with the perimeter (1 mm resampling): a 300 m sliver took over 10 s here,
  // linear, not a hang (corpus/contour_file/huge_thin_triangle), and no hand holds it.
  if (c.vertices.size() > 200 || c.perimeter_mm > 5000) return 0;
  try {
    (void)rankContour(c);
  } catch (const InputError&) {
  }
  return 0;
}
