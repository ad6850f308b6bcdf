// The whole per-frame pipeline: levelling then extraction, and its JSON form.
#pragma once
#include <optional>
#include <string>

#include "domus/cloud.hpp"
#include "domus/extraction.hpp"
#include "domus/levelling.hpp"
#include "domus/recognition.hpp"

namespace domus {

struct PipelineOptions {
  LevellingParams levelling;                  // used when no transform is given
  std::optional<Eigen::Matrix4d> transform;   // sensor -> base, when known
  std::optional<double> camera_height_m;      // with camera_pitch_deg: transform_from_height_pitch
  std::optional<double> camera_pitch_deg;
  ExtractionParams extraction;
};

struct SceneResult {
  Cloud base;               // the input cloud expressed in the base frame
  Levelling levelling;      // the transform used and how it was obtained
  Extraction extraction;    // the components
  double levelling_ms = 0;  // time spent estimating/applying the transform [ms]
  std::size_t input_points = 0, valid_points = 0;
  bool organized = false;
  std::uint32_t width = 0, height = 0;
  std::string path;
};

// Levels and extracts. Throws domus::Error.
SceneResult process(const Cloud& sensor_cloud, const PipelineOptions& options);

// recognise() on the scene's components, with params.sensor_height_m (when NaN) taken from
// the transform used: the height of the sensor's origin in the base frame (left NaN for an
// input declared in the base frame, levelling method "identity": the sensor is unknown).
Recognition recognise(const SceneResult& scene, const std::vector<Model>& models, RecognitionParams params);

// The JSON object of `domus extract --json` (see README, "JSON output").
std::string to_json(const SceneResult& result, int indent = -1);

}  // namespace domus
