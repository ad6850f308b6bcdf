// Pictures of a scene: a top view and a side view of the base-frame cloud with each
// component in its own colour and labelled with its id.
#pragma once
#include <string>

#include "domus/cloud.hpp"
#include "domus/extraction.hpp"

namespace domus {

struct RenderParams {
  int view_px = 640;            // width and height of each of the two views [pixels]
  double margin_m = 0.10;       // space around the scene's extent [m]
  bool draw_footprints = true;  // outline each component's footprint in the top view
};

// Writes a PNG with the top view (x forward up the image, y left to the left) beside the side
// view (x to the right, z up). Throws domus::Error(permission) when the file cannot be written.
void render_png(const Cloud& base_cloud, const Extraction& extraction, const std::string& path,
                const RenderParams& params = {});

}  // namespace domus
