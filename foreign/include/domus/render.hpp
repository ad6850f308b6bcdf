// Pictures of a scene: a top view and a side view of the base-frame cloud with each
// component in its own colour and labelled with its id.
#pragma once
#include <array>
#include <cstdint>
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
// view (x to the right, z up), both at the same scale; the image is 2*view_px wide and
// view_px high. Throws domus::Error(permission) when the file cannot be written.
// Throws domus::Error(domain) for parameters outside their domain (view_px outside
// [64, 8192], margin_m outside [0, 100] m) and domus::Error(empty) when the cloud has no
// valid point.
void render_png(const Cloud& base_cloud, const Extraction& extraction, const std::string& path,
                const RenderParams& params = {});

// The colour (R, G, B in 0..255) in which render_png paints the points of
// extraction.components[index]: distinct saturated colours, far from the grey of the rest.
std::array<std::uint8_t, 3> component_colour(std::size_t index);

}  // namespace domus
