// Where a contour comes from: built-in shape names first, else a file by its extension.
#include "gripsim/io/shape_source.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <sstream>

#include "gripsim/error.hpp"
#include "io_util.hpp"

namespace gripsim::io {
namespace detail {
const std::map<std::string, std::string>& builtinShapeTexts();  // generated at build time
}  // namespace detail

namespace {

const std::vector<std::string> kContourExtensions = {".txt", ".csv", ".contour"};
const std::vector<std::string> kImageExtensions = {".png", ".jpg", ".jpeg", ".bmp",
                                                   ".pgm", ".ppm", ".tif", ".tiff"};
const std::vector<std::string> kMeshExtensions = {".stl", ".obj", ".ply", ".gltf", ".glb", ".off"};

bool contains(const std::vector<std::string>& list, const std::string& s) {
  return std::find(list.begin(), list.end(), s) != list.end();
}

std::string joined(const std::vector<std::string>& list) {
  std::string out;
  for (const auto& s : list) out += (out.empty() ? "" : " ") + s;
  return out;
}

const std::string& builtinText(const std::string& name) {
  const auto& texts = detail::builtinShapeTexts();
  const auto it = texts.find(name);
  if (it == texts.end())
    throw InputError(name, "not a built-in shape (gripsim shapes lists them)");
  return it->second;
}

}  // namespace

std::vector<std::string> builtinShapeNames() {
  std::vector<std::string> names;
  for (const auto& [name, text] : detail::builtinShapeTexts()) names.push_back(name);
  return names;  // std::map keeps them sorted
}

std::string builtinShapeDescription(const std::string& name) {
  std::istringstream in(builtinText(name));
  std::string line;
  while (std::getline(in, line)) {
    const size_t b = line.find_first_not_of(" \t");
    if (b == std::string::npos || line[b] != '#') continue;
    const size_t t = line.find_first_not_of(" \t#", b);
    if (t == std::string::npos) continue;  // a bare '#' line
    size_t e = line.find_last_not_of(" \t\r");
    return line.substr(t, e + 1 - t);
  }
  return "";
}

bool isBuiltinShape(const std::string& name) {
  return detail::builtinShapeTexts().count(name) > 0;
}

Contour builtinShape(const std::string& name) { return parseContourText(builtinText(name), name); }

Contour loadShape(const std::string& shape, const ImageScale& scale, LoadNotes* notes) {
  if (shape.empty()) throw InputError("SHAPE", "empty shape name");
  const bool scaled = scale.mm_per_px != 0 || scale.size_mm != 0;
  auto noteUnusedScale = [&] {
    if (scaled && notes)
      notes->lines.push_back("--mm-per-px and --size-mm ignored: only images need a scale");
  };
  if (isBuiltinShape(shape)) {
    noteUnusedScale();
    return builtinShape(shape);
  }
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(shape, ec);
  if (ec || !fs::exists(st))
    throw InputError(shape, "no such file or built-in shape (gripsim shapes lists them)");
  if (fs::is_directory(st)) throw InputError(shape, "is a directory, not a shape file");
  const std::string ext = lowerExtension(shape);
  if (contains(kContourExtensions, ext)) {
    noteUnusedScale();
    return readContourFile(shape);
  }
  if (contains(kImageExtensions, ext)) return readSilhouetteImage(shape, scale, notes);
  if (contains(kMeshExtensions, ext)) {
    noteUnusedScale();
    return readMeshSilhouette(shape, notes, scale.mesh_mm_per_unit);
  }
  throw InputError(shape, (ext.empty() ? std::string("no file extension")
                                      : "unknown file type '" + ext + "'") +
                              ": contour files " +
                              joined(kContourExtensions) + ", images " + joined(kImageExtensions) +
                              ", meshes " + joined(kMeshExtensions));
}

}  // namespace gripsim::io
