// Benchmark of recognition (domus::recognise, core paper §6) against all six category models
// and their views, on the real 640x480 frames of data/pcl/, and of extraction + recognition
// together (the target: at most 5 ms median on one core, levelling given, i.e. the
// robot knows its sensor pose; see docs/recognition.md "Speed").
//
//   domus_recognise/<frame>          recognise() on the components extracted once
//   domus_extract_recognise/<frame>  extract() + mark_hidden_tops() + recognise() on the
//                                    levelled cloud (what process() and recognise() do)
//   domus_hidden_tops/<frame>        mark_hidden_tops() alone (docs/extraction.md §4)
//
// The models are exported from models/*.pl by library(domus_models) with swipl once, before
// timing (the JSON is parsed once too). Runs inside domus_bench (its main is in
// bench_extraction.cpp): `build/bin/domus_bench --benchmark_filter=recognise`.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "domus/cloud.hpp"
#include "domus/extraction.hpp"
#include "domus/input.hpp"
#include "domus/levelling.hpp"
#include "domus/model.hpp"
#include "domus/recognition.hpp"

namespace {

std::string export_models() {
  const std::string cmd = std::string("swipl -q -p library=") + DOMUS_SOURCE_DIR +
                          "/prolog -g \"use_module(library(domus_models)),domus_models_json(all,J),write(J)\" -t halt 2>/dev/null";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  std::string out;
  if (!pipe) return out;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe.get())) > 0) out.append(buf, n);
  return out;
}

struct RecFrame {
  domus::Cloud base;
  domus::Extraction x;
  std::vector<domus::Model> models;
  Eigen::Matrix4d sensor_to_base = Eigen::Matrix4d::Identity();  // from the levelling
  double sensor_height_m = 0;  // from the levelling, for rule 26
  std::string error;
};

RecFrame& frame(const std::string& name) {
  static std::vector<std::pair<std::string, std::unique_ptr<RecFrame>>> cache;
  for (auto& [n, f] : cache)
    if (n == name) return *f;
  auto f = std::make_unique<RecFrame>();
  try {
    const domus::Cloud sensor = domus::load_cloud(std::string(DOMUS_SOURCE_DIR) + "/data/pcl/" + name + ".pcd");
    const domus::Levelling lv = domus::estimate_levelling(sensor, {});
    f->base = domus::transform_cloud(sensor, lv.sensor_to_base);
    f->sensor_to_base = lv.sensor_to_base;
    f->sensor_height_m = lv.sensor_to_base(2, 3);
    f->x = domus::extract(f->base);
    domus::mark_hidden_tops(f->base, f->sensor_to_base, f->x.components);
    const std::string json = export_models();
    if (json.empty()) throw std::runtime_error("swipl could not export the models");
    f->models = domus::models_from_json(json);
  } catch (const std::exception& e) {
    f->error = e.what();
  }
  cache.emplace_back(name, std::move(f));
  return *cache.back().second;
}

void BM_recognise(benchmark::State& state, const std::string& name) {
  RecFrame& f = frame(name);
  if (!f.error.empty()) {
    state.SkipWithError(f.error.c_str());
    return;
  }
  domus::RecognitionParams p;
  p.sensor_height_m = f.sensor_height_m;
  std::size_t detections = 0;
  for (auto _ : state) {
    const domus::Recognition r = domus::recognise(f.x.components, f.models, p);
    detections = r.detections.size();
    benchmark::DoNotOptimize(detections);
  }
  state.counters["components"] = static_cast<double>(f.x.components.size());
  state.counters["detections"] = static_cast<double>(detections);
  state.counters["models"] = static_cast<double>(f.models.size());
}

void BM_extract_recognise(benchmark::State& state, const std::string& name) {
  RecFrame& f = frame(name);
  if (!f.error.empty()) {
    state.SkipWithError(f.error.c_str());
    return;
  }
  domus::RecognitionParams p;
  p.sensor_height_m = f.sensor_height_m;
  domus::ExtractionParams xp;
  xp.keep_indices = false;
  for (auto _ : state) {
    domus::Extraction x = domus::extract(f.base, xp);
    domus::mark_hidden_tops(f.base, f.sensor_to_base, x.components);
    const domus::Recognition r = domus::recognise(x.components, f.models, p);
    benchmark::DoNotOptimize(r.detections.data());
  }
}

void BM_hidden_tops(benchmark::State& state, const std::string& name) {
  RecFrame& f = frame(name);
  if (!f.error.empty()) {
    state.SkipWithError(f.error.c_str());
    return;
  }
  std::vector<domus::Component> cs = f.x.components;
  for (auto _ : state) {
    domus::mark_hidden_tops(f.base, f.sensor_to_base, cs);
    benchmark::DoNotOptimize(cs.data());
  }
  int hidden = 0;
  for (const domus::Component& c : cs) hidden += c.top_hidden;
  state.counters["hidden"] = hidden;
}

const bool registered = [] {
  for (const std::string name : {"office1", "region_growing_rgb_tutorial"}) {
    benchmark::RegisterBenchmark(("domus_recognise/" + name).c_str(), BM_recognise, name)
        ->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)->MinTime(0.5);
    benchmark::RegisterBenchmark(("domus_extract_recognise/" + name).c_str(), BM_extract_recognise, name)
        ->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)->MinTime(0.5);
    benchmark::RegisterBenchmark(("domus_hidden_tops/" + name).c_str(), BM_hidden_tops, name)
        ->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)->MinTime(0.5);
  }
  return true;
}();

}  // namespace
