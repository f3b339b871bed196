// 2D figures of grips in the style of the thesis's figures 2.1(d), 4.1-4.3 and 5.1, and the
// region-space plot of its clustering (figure 5.7). Drawn with OpenCV, anti-aliased; OpenCV
// stays inside core/io, callers see an Image (raster.hpp; writePng writes it).
#pragma once

#include <vector>

#include "gripsim/analysis.hpp"
#include "gripsim/io/raster.hpp"
#include "gripsim/ranking.hpp"

namespace gripsim::io {

// Where the world (mm, y up) lands in a figure (px, y down): for tests and overlays.
struct PixelMap {
  double px_per_mm = 1;
  Vec2 centre_mm{0, 0};   // this world point ...
  Vec2 centre_px{0, 0};   // ... is drawn here
  Vec2 toPixel(const Vec2& p_mm) const {
    return {centre_px.x() + (p_mm.x() - centre_mm.x()) * px_per_mm,
            centre_px.y() - (p_mm.y() - centre_mm.y()) * px_per_mm};
  }
};

struct DrawStyle {
  int width_px = 640;    // the whole figure, legend and caption included
  int height_px = 640;
  bool legend = true;    // symbol legend in the top-left corner
};

// One configuration: contour, grasping regions thicker and numbered, centroid and inertia
// axes, contacts, ideal (normal) and real finger forces as arrows, force focus C_G and real
// focus C_C, palm and finger lines with the thumb marked, a mm scale bar, and the rank and
// overall quality as the caption under the grip.
Image drawConfiguration(const Ranking& r, int config_id, const DrawStyle& style = {},
                        PixelMap* map = nullptr);

// One grasp, as figures 4.1 and 4.2: regions, contacts P1-P3 and their triangle, ideal
// forces N_i with the criterion's friction cones, the force focus C_G (two-finger: the
// triangle centre C_T), centroid and axes; the grasp rank and quality as the caption.
Image drawGrasp(const Ranking& r, int grasp_id, const DrawStyle& style = {}, PixelMap* map = nullptr);

// The object alone with its numbered grasping regions, centroid and axes (figure 2.1(d)).
Image drawRegions(const Ranking& r, const DrawStyle& style = {});

// The given configurations (ids, in order) as a grid of panel_px square panels.
Image drawContactSheet(const Ranking& r, const std::vector<int>& config_ids, int columns,
                       int panel_px);

// Figure 5.7 as three 2D projections of the region space (F1-F2, F1-thumb, F2-thumb): each
// configuration's rank in its cell, local minima in bold red, cells tinted by chain cluster.
// clusters must come from clusterConfigurations(r).
Image drawRegionSpace(const Ranking& r, const ClusterResult& clusters, int panel_px);

}  // namespace gripsim::io
