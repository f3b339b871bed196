// Where a contour comes from: a built-in shape name, a contour file, a silhouette image or
// a mesh seen from above. Adapters around the core (OpenCV, assimp, text files); the core
// itself never reads files.
#pragma once

#include <string>
#include <vector>

#include "gripsim/contour.hpp"

namespace gripsim::io {

struct ImageScale {
  double mm_per_px = 0;  // > 0 when given
  double size_mm = 0;    // > 0 when given: the object's longest bounding-box side, mm
};

// How a mesh file's coordinates map to the top view: its length unit and its up axis.
struct MeshUnits {
  double mm_per_unit = 0;  // > 0 when given (--mesh-unit); otherwise the file is read in mm
  char up = 'z';           // 'x', 'y' or 'z': the top view looks down this axis
};

// mm per unit of "mm", "cm", "m", "in"; 0 for anything else.
double meshUnitMm(const std::string& unit);

// Non-fatal remarks a loader makes (several objects, holes ...), printed by the caller.
struct LoadNotes {
  std::vector<std::string> lines;
};

// Reads a contour file: one vertex per line, "x y" or "x,y" in mm; blank lines and '#'
// comments ignored; closed implicitly; either orientation.
Contour readContourFile(const std::string& path);
Contour parseContourText(const std::string& text, const std::string& source);

// Outer contour of the largest blob of a silhouette image (PNG, JPEG, BMP ...), y flipped to
// counter-clockwise, scaled by `scale` (one of its two fields must be set).
Contour readSilhouetteImage(const std::string& path, const ImageScale& scale, LoadNotes* notes);

// Top-view silhouette of a mesh (STL, OBJ, PLY, glTF): the outer boundary of the union of its
// triangles projected along the up axis (z: on xy; y: on (x, -z); x: on (y, z), right-handed
// seen from above), scaled to mm by units.mm_per_unit (mm when not given). An extent that is
// absurd in mm but sensible in metres says "pass --mesh-unit m". height_mm is the mesh's extent
// along the up axis (the prism the physics stands on the table).
Contour readMeshSilhouette(const std::string& path, LoadNotes* notes);
Contour readMeshSilhouette(const std::string& path, const MeshUnits& units, LoadNotes* notes);

// Built-in shapes (models/objects, embedded in the executable at build time).
std::vector<std::string> builtinShapeNames();
std::string builtinShapeDescription(const std::string& name);  // first comment line
bool isBuiltinShape(const std::string& name);
Contour builtinShape(const std::string& name);

// Dispatches on SHAPE as the command line gives it: a built-in name, else a file by its
// extension. Throws InputError(SHAPE, ...) naming the problem.
Contour loadShape(const std::string& shape, const ImageScale& scale, LoadNotes* notes);
Contour loadShape(const std::string& shape, const ImageScale& scale, const MeshUnits& mesh,
                  LoadNotes* notes);

}  // namespace gripsim::io
