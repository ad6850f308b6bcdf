// Input stage: point-cloud files and depth images into domus::Cloud.
#pragma once
#include <string>

#include "domus/cloud.hpp"

namespace domus {

// How the integer values of a 16-bit depth PNG map to metres.
enum class DepthEncoding {
  scale,        // depth_m = value * DepthImageParams::depth_scale_m
  tum,          // TUM RGB-D: depth_m = value / 5000
  millimetres,  // Redwood / Kinect v2 / EMSANet: depth_m = value / 1000
  sun           // SUN RGB-D: 16-bit rotate right by 3 bits, then / 1000
};

struct DepthImageParams {
  double fx = 525.0;          // focal length x [pixels]
  double fy = 525.0;          // focal length y [pixels]
  double cx = 319.5;          // principal point x [pixels]
  double cy = 239.5;          // principal point y [pixels]
  DepthEncoding encoding = DepthEncoding::millimetres;
  double depth_scale_m = 0.001;  // metres per unit, used with DepthEncoding::scale only
  double max_depth_m = 10.0;     // farther readings are treated as invalid [m]
};

// Checks every depth-image parameter (whatever the encoding): focal lengths in [1, 1e6] pixels,
// principal point within 1e6 pixels, max_depth_m > 0 (infinity: no cut), depth_scale_m finite
// and > 0. Throws domus::Error(domain) whose culprit is the field's name ("fx", ...,
// "depth_scale_m", "max_depth_m"). load_depth_png calls it; front-ends call it to check their
// options before any file is read.
void validate(const DepthImageParams& params);

// Reads a PCD (ascii, binary, binary_compressed; organized or not; x y z with optional
// rgb/rgba/label) or a PLY point cloud, chosen by the file's extension.
// Throws domus::Error (existence, permission, format, empty).
Cloud load_cloud(const std::string& path);

// Reads a 16-bit single-channel depth PNG and back-projects it with a pinhole model into an
// organized cloud in the camera optical frame (x right, y down, z forward). Zero depth and
// readings beyond max_depth_m become NaN points.
// Throws domus::Error: domain (bad params; culprit = the parameter's name, e.g. "fx"; also
// "cx"/"cy" when the principal point lies more than a quarter of the image's width/height
// from its centre: intrinsics of another image size, such as the defaults on a non-640x480 image),
// existence, permission, format (not a 16-bit grayscale PNG), empty (no valid pixel).
Cloud load_depth_png(const std::string& path, const DepthImageParams& params);

// Parses a depth-encoding name: "tum", "mm"/"millimetres"/"millimeters", "sun", or "scale"
// (case-insensitive). Throws domus::Error(domain, ..., name) for anything else.
DepthEncoding parse_depth_encoding(const std::string& name);

}  // namespace domus
