// Benchmark of the extraction stage (domus::extract) against PCL's plane segmentation, on the
// real organized frames shipped in data/pcl/. See docs/benchmarks.md for how to run it and for
// the numbers.
//
// For every frame, in one run:
//   domus_levelling      estimate_levelling + transform_cloud (done once outside every other
//                        timed loop; timed here on its own for completeness)
//   domus_transform      transform_cloud alone: the levelling cost when the robot knows the
//                        sensor pose (--transform, --camera-height/--pitch)
//   domus_extract        extract() on the levelled cloud; the per-stage split of
//                        Extraction::timing is reported as counters (ms per iteration)
//   pcl_normals_cov      IntegralImageNormalEstimation, COVARIANCE_MATRIX (the method PCL's
//                        organized segmentation demo uses with OrganizedMultiPlaneSegmentation)
//   pcl_normals_avg3d    IntegralImageNormalEstimation, AVERAGE_3D_GRADIENT (PCL's fastest one)
//   pcl_omps_segment     OrganizedMultiPlaneSegmentation::segmentAndRefine on precomputed
//                        COVARIANCE_MATRIX normals
//   pcl_omps_total_cov   normals (COVARIANCE_MATRIX) + segmentAndRefine, i.e. what a user pays
//   pcl_omps_total_avg3d normals (AVERAGE_3D_GRADIENT) + segmentAndRefine
//   pcl_sac_plane_it50   SACSegmentation, one plane, SACMODEL_PLANE, SAC_RANSAC, 0.02 m, on the
//                        NaN-free cloud, PCL's default 50 iterations
//   pcl_sac_plane_it1000 the same with setMaxIterations(1000) (RANSAC may stop earlier when its
//                        0.99 probability is reached)
// PCL runs on the sensor-frame cloud (plane segmentation does not care about the frame); ours on
// the levelled cloud it needs. Loading is never timed. Every benchmark reports its median over
// kRepetitions repetitions (plus mean, stddev, cv).
#include <benchmark/benchmark.h>

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/common/angles.h>
#include <pcl/features/integral_image_normal.h>
#include <pcl/filters/filter.h>
#include <pcl/io/pcd_io.h>
#include <pcl/pcl_config.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/organized_multi_plane_segmentation.h>
#include <pcl/segmentation/planar_region.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <cstdio>
#include <exception>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "domus/cloud.hpp"
#include "domus/error.hpp"
#include "domus/extraction.hpp"
#include "domus/input.hpp"
#include "domus/levelling.hpp"

namespace {

constexpr int kRepetitions = 5;  // repetitions per benchmark; the median of these is reported
constexpr double kMinTimeS = 0.5;  // each repetition of a fast benchmark runs at least this [s]
constexpr int kSacIterations = 3;  // benchmark iterations per repetition for SAC (slow) [-]

// PCL parameters (documented in docs/benchmarks.md).
// IntegralImageNormalEstimation border threshold: a depth step above 2*f*(depth+1) ends the
// smoothing window (PCL's formula) [m per m of depth]
constexpr float kNormalMaxDepthChange = 0.02f;
constexpr float kNormalSmoothing = 10.0f;       // IntegralImageNormalEstimation smoothing size [pixels]
constexpr unsigned kOmpsMinInliers = 1000;      // OMPS minimum plane size (PCL default) [points]
constexpr double kOmpsAngularDeg = 3.0;         // OMPS angular threshold (PCL default) [deg]
constexpr double kOmpsDistanceM = 0.02;         // OMPS distance threshold (PCL default) [m]
constexpr double kSacDistanceM = 0.02;          // SAC plane inlier distance [m]

using PclCloud = pcl::PointCloud<pcl::PointXYZ>;
using PclNormals = pcl::PointCloud<pcl::Normal>;
using NormalMethod = pcl::IntegralImageNormalEstimation<pcl::PointXYZ, pcl::Normal>::NormalEstimationMethod;
using Regions = std::vector<pcl::PlanarRegion<pcl::PointXYZ>,
                            Eigen::aligned_allocator<pcl::PlanarRegion<pcl::PointXYZ>>>;

// One frame, prepared once before any benchmark runs.
struct Frame {
  std::string name;  // short name used in the benchmark names
  std::string path;
  std::string domus_error;  // non-empty: domus could not read or level it; its benchmarks skip
  std::string pcl_error;    // non-empty: PCL could not read it; the PCL benchmarks skip
  domus::Cloud sensor;  // as read by domus::load_cloud
  domus::Cloud base;    // levelled once (estimate_levelling + transform_cloud)
  std::string levelling_method;
  Eigen::Matrix4d sensor_to_base = Eigen::Matrix4d::Identity();
  PclCloud::Ptr organized{new PclCloud};  // sensor frame, organized, NaNs kept (for OMPS)
  PclCloud::Ptr dense{new PclCloud};      // NaNs removed (for SAC)
  PclNormals::Ptr normals_cov{new PclNormals};  // COVARIANCE_MATRIX normals (segment-only bench)
};

void compute_normals(const PclCloud::ConstPtr& cloud, NormalMethod method, PclNormals& out) {
  pcl::IntegralImageNormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setNormalEstimationMethod(method);
  ne.setMaxDepthChangeFactor(kNormalMaxDepthChange);
  ne.setNormalSmoothingSize(kNormalSmoothing);
  ne.setInputCloud(cloud);
  ne.compute(out);
}

// Runs OMPS with refinement; returns the number of planar regions.
std::size_t segment_planes(const PclCloud::ConstPtr& cloud, const PclNormals::ConstPtr& normals) {
  pcl::OrganizedMultiPlaneSegmentation<pcl::PointXYZ, pcl::Normal, pcl::Label> mps;
  mps.setMinInliers(kOmpsMinInliers);
  mps.setAngularThreshold(pcl::deg2rad(kOmpsAngularDeg));
  mps.setDistanceThreshold(kOmpsDistanceM);
  mps.setInputNormals(normals);
  mps.setInputCloud(cloud);
  Regions regions;
  std::vector<pcl::ModelCoefficients> coefficients;
  std::vector<pcl::PointIndices> inliers, label_indices, boundary_indices;
  pcl::PointCloud<pcl::Label>::Ptr labels(new pcl::PointCloud<pcl::Label>);
  mps.segmentAndRefine(regions, coefficients, inliers, labels, label_indices, boundary_indices);
  benchmark::DoNotOptimize(labels->points.data());
  return regions.size();
}

Frame prepare_frame(const std::string& name, const std::string& path) {
  Frame f;
  f.name = name;
  f.path = path;
  try {
    f.sensor = domus::load_cloud(path);
    const domus::Levelling lev = domus::estimate_levelling(f.sensor);
    f.base = domus::transform_cloud(f.sensor, lev.sensor_to_base);
    f.levelling_method = lev.method;
    f.sensor_to_base = lev.sensor_to_base;
  } catch (const std::exception& e) {
    f.domus_error = std::string("domus could not read or level ") + path + ": " + e.what();
  }
  if (pcl::io::loadPCDFile(path, *f.organized) != 0 || !f.organized->isOrganized()) {
    f.pcl_error = "PCL could not read " + path + " as an organized cloud";
    return f;
  }
  pcl::Indices kept;
  pcl::removeNaNFromPointCloud(*f.organized, *f.dense, kept);
  compute_normals(f.organized, NormalMethod::COVARIANCE_MATRIX, *f.normals_cov);
  return f;
}

bool skip(benchmark::State& state, const std::string& error) {
  if (error.empty()) return false;
  state.SkipWithError(error.c_str());
  return true;
}

void BM_domus_levelling(benchmark::State& state, const Frame* f) {
  if (skip(state, f->domus_error)) return;
  for (auto _ : state) {
    const domus::Levelling lev = domus::estimate_levelling(f->sensor);
    domus::Cloud base = domus::transform_cloud(f->sensor, lev.sensor_to_base);
    benchmark::DoNotOptimize(base.xyz.data());
  }
  state.counters["points"] = static_cast<double>(f->sensor.size());
}

void BM_domus_transform(benchmark::State& state, const Frame* f) {
  if (skip(state, f->domus_error)) return;
  for (auto _ : state) {
    domus::Cloud base = domus::transform_cloud(f->sensor, f->sensor_to_base);
    benchmark::DoNotOptimize(base.xyz.data());
  }
  state.counters["points"] = static_cast<double>(f->sensor.size());
}

// `params`: the defaults `domus extract` uses, or those with every pixel read or the range of
// before 2026-12-22 (docs/benchmarks.md).
void BM_domus_extract(benchmark::State& state, const Frame* f, domus::ExtractionParams params) {
  if (skip(state, f->domus_error)) return;
  std::vector<std::string> stage_order;
  std::map<std::string, double> stage_ms;  // summed over iterations [ms]
  double total_ms = 0;
  std::size_t n_h = 0, n_v = 0, n_l = 0;
  for (auto _ : state) {
    domus::Extraction ex = domus::extract(f->base, params);
    benchmark::DoNotOptimize(ex.components.data());
    state.PauseTiming();
    for (const auto& t : ex.timing) {
      if (stage_ms.find(t.stage) == stage_ms.end()) stage_order.push_back(t.stage);
      stage_ms[t.stage] += t.ms;
    }
    total_ms += ex.total_ms;
    n_h = n_v = n_l = 0;
    for (const auto& c : ex.components) {
      n_h += c.type == domus::ComponentType::horizontal;
      n_v += c.type == domus::ComponentType::vertical;
      n_l += c.type == domus::ComponentType::leg;
    }
    state.ResumeTiming();
  }
  // Counters are averaged per iteration: ms per extract() call. The index prefix keeps the
  // stages in pipeline order in the (alphabetical) output.
  for (std::size_t i = 0; i < stage_order.size(); ++i) {
    char key[96];
    std::snprintf(key, sizeof key, "s%zu_%s_ms", i + 1, stage_order[i].c_str());
    state.counters[key] =
        benchmark::Counter(stage_ms[stage_order[i]], benchmark::Counter::kAvgIterations);
  }
  state.counters["stages_total_ms"] = benchmark::Counter(total_ms, benchmark::Counter::kAvgIterations);
  state.counters["horizontal"] = static_cast<double>(n_h);
  state.counters["vertical"] = static_cast<double>(n_v);
  state.counters["legs"] = static_cast<double>(n_l);
  state.counters["points"] = static_cast<double>(f->base.count_valid());
}

void BM_pcl_normals(benchmark::State& state, const Frame* f, NormalMethod method) {
  if (skip(state, f->pcl_error)) return;
  PclNormals normals;
  for (auto _ : state) {
    compute_normals(f->organized, method, normals);
    benchmark::DoNotOptimize(normals.points.data());
  }
  state.counters["points"] = static_cast<double>(f->organized->size());
}

void BM_pcl_omps_segment(benchmark::State& state, const Frame* f) {
  if (skip(state, f->pcl_error)) return;
  std::size_t planes = 0;
  for (auto _ : state) planes = segment_planes(f->organized, f->normals_cov);
  state.counters["planes"] = static_cast<double>(planes);
}

void BM_pcl_omps_total(benchmark::State& state, const Frame* f, NormalMethod method) {
  if (skip(state, f->pcl_error)) return;
  std::size_t planes = 0;
  for (auto _ : state) {
    PclNormals::Ptr normals(new PclNormals);
    compute_normals(f->organized, method, *normals);
    planes = segment_planes(f->organized, normals);
  }
  state.counters["planes"] = static_cast<double>(planes);
}

void BM_pcl_sac_plane(benchmark::State& state, const Frame* f, int max_iterations) {
  if (skip(state, f->pcl_error)) return;
  std::size_t inliers = 0;
  for (auto _ : state) {
    pcl::SACSegmentation<pcl::PointXYZ> seg;  // not random: PCL seeds its RNG with a constant
    seg.setOptimizeCoefficients(true);
    seg.setModelType(pcl::SACMODEL_PLANE);
    seg.setMethodType(pcl::SAC_RANSAC);
    seg.setDistanceThreshold(kSacDistanceM);
    seg.setMaxIterations(max_iterations);
    seg.setInputCloud(f->dense);
    pcl::PointIndices plane;
    pcl::ModelCoefficients coefficients;
    seg.segment(plane, coefficients);
    inliers = plane.indices.size();
    benchmark::DoNotOptimize(coefficients.values.data());
  }
  state.counters["inliers"] = static_cast<double>(inliers);
  state.counters["points"] = static_cast<double>(f->dense->size());
}

benchmark::internal::Benchmark* fast(benchmark::internal::Benchmark* b) {
  return b->Unit(benchmark::kMillisecond)
      ->MinTime(kMinTimeS)
      ->Repetitions(kRepetitions)
      ->ReportAggregatesOnly(true);
}

benchmark::internal::Benchmark* slow(benchmark::internal::Benchmark* b) {
  return b->Unit(benchmark::kMillisecond)
      ->Iterations(kSacIterations)
      ->Repetitions(kRepetitions)
      ->ReportAggregatesOnly(true);
}

void register_frame(const Frame* f) {
  const std::string s = "/" + f->name;
  fast(benchmark::RegisterBenchmark(("domus_levelling" + s).c_str(), BM_domus_levelling, f));
  fast(benchmark::RegisterBenchmark(("domus_transform" + s).c_str(), BM_domus_transform, f));
  domus::ExtractionParams every_pixel, every_pixel_15m;
  every_pixel.checkerboard = every_pixel_15m.checkerboard = false;
  every_pixel_15m.max_range_m = 15.0;
  fast(benchmark::RegisterBenchmark(("domus_extract" + s).c_str(), BM_domus_extract, f, domus::ExtractionParams{}));
  fast(benchmark::RegisterBenchmark(("domus_extract_every_pixel" + s).c_str(), BM_domus_extract, f, every_pixel));
  fast(benchmark::RegisterBenchmark(("domus_extract_every_pixel_15m" + s).c_str(), BM_domus_extract, f,
                                    every_pixel_15m));
  fast(benchmark::RegisterBenchmark(("pcl_normals_cov" + s).c_str(), BM_pcl_normals, f,
                                    NormalMethod::COVARIANCE_MATRIX));
  fast(benchmark::RegisterBenchmark(("pcl_normals_avg3d" + s).c_str(), BM_pcl_normals, f,
                                    NormalMethod::AVERAGE_3D_GRADIENT));
  fast(benchmark::RegisterBenchmark(("pcl_omps_segment" + s).c_str(), BM_pcl_omps_segment, f));
  fast(benchmark::RegisterBenchmark(("pcl_omps_total_cov" + s).c_str(), BM_pcl_omps_total, f,
                                    NormalMethod::COVARIANCE_MATRIX));
  fast(benchmark::RegisterBenchmark(("pcl_omps_total_avg3d" + s).c_str(), BM_pcl_omps_total, f,
                                    NormalMethod::AVERAGE_3D_GRADIENT));
  slow(benchmark::RegisterBenchmark(("pcl_sac_plane_it50" + s).c_str(), BM_pcl_sac_plane, f, 50));
  slow(benchmark::RegisterBenchmark(("pcl_sac_plane_it1000" + s).c_str(), BM_pcl_sac_plane, f,
                                    1000));
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;

  const std::string data = std::string(DOMUS_SOURCE_DIR) + "/data/pcl/";
  // Frames live for the whole run: the registered benchmarks point at them.
  static std::vector<std::unique_ptr<Frame>> frames;
  frames.push_back(std::make_unique<Frame>(prepare_frame("office1", data + "office1.pcd")));
  frames.push_back(std::make_unique<Frame>(
      prepare_frame("region_growing_rgb_tutorial", data + "region_growing_rgb_tutorial.pcd")));

  benchmark::AddCustomContext("pcl_version", PCL_VERSION_PRETTY);
  for (const auto& f : frames) {
    for (const std::string* e : {&f->domus_error, &f->pcl_error})
      if (!e->empty()) std::fprintf(stderr, "error: %s\n", e->c_str());
    if (!f->domus_error.empty()) continue;
    benchmark::AddCustomContext(
        f->name, std::to_string(f->sensor.width) + "x" + std::to_string(f->sensor.height) + ", " +
                     std::to_string(f->base.count_valid()) + " valid points, levelling " +
                     f->levelling_method);
  }
  for (const auto& f : frames) register_frame(f.get());

  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  for (const auto& f : frames)
    if (!f->domus_error.empty() || !f->pcl_error.empty()) return 1;  // a failed run
  return 0;
}
