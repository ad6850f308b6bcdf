// Query round trips through the embedded knowledge base (libdomus_kb) and through the JSON
// service (domus_serve on loopback, one kept-alive HTTP/1.1 connection). Each iteration is one
// round trip, timed on its own; the counters p50_us and p99_us are the median and the 99th
// percentile of those times [microseconds].
//
// The map: office1's recognised scene (data/pcl/office1.pcd: two chairs, a dining table and an
// unknown piece, each with its occupancy grid) perceived from 250 robot poses 12 m apart (out of
// each other's view), so that the world map holds 1,000 furniture instances and 1,000 supporting
// surfaces, as place_for/3 sees them after 250 observations. Built once, before anything is timed.
#include <arpa/inet.h>
#include <benchmark/benchmark.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "domus/kb.hpp"

namespace {

using domus::kb::KnowledgeBase;
using domus::kb::Value;
using domus::kb::Var;
using Clock = std::chrono::steady_clock;

KnowledgeBase& bench_kb() {
  static KnowledgeBase* kb = [] {
    domus::kb::Options o;
    o.libraries = domus::kb::kWorldMap;
    auto* k = new KnowledgeBase(o);
    k->ask("domus_load_cloud(" + domus::kb::quoted(DOMUS_SOURCE_DIR "/data/pcl/office1.pcd") + ", C), "
           "domus_scene(C, Scene, []), scene_recognition(Scene, Rec, []), "
           "assertz(user:bench_office1(C, Rec)), "
           "forall(between(0, 249, K), "
           "  ( X is (K mod 16) * 12.0, Y is (K // 16) * 12.0, "
           "    perceive(Rec, [1,0,0,X, 0,1,0,Y, 0,0,1,0, 0,0,0,1], [cloud(C)]) ))");
    auto n = k->once("aggregate_all(count, map_instance(_, _, present), N)");
    if (!n || (*n)["N"].as_integer() != 1000)
      throw std::runtime_error("bench_kb: the map has " + (n ? (*n)["N"].to_text() : "no") + " instances, not 1000");
    return k;
  }();
  return *kb;
}

void report(benchmark::State& state, std::vector<double>& us) {
  if (us.empty()) return;
  std::sort(us.begin(), us.end());
  state.counters["p50_us"] = us[us.size() / 2];
  state.counters["p99_us"] = us[std::min(us.size() - 1, us.size() * 99 / 100)];
}

template <class F>
void timed(benchmark::State& state, F&& round_trip) {
  std::vector<double> us;
  us.reserve(1 << 16);
  for (auto _ : state) {
    const auto t0 = Clock::now();
    round_trip();
    us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  report(state, us);
}

void BM_kb_true(benchmark::State& state) {
  auto& kb = bench_kb();
  timed(state, [&] { benchmark::DoNotOptimize(kb.once("true")); });
}
BENCHMARK(BM_kb_true);

void BM_kb_typed_default_options(benchmark::State& state) {
  auto& kb = bench_kb();
  timed(state, [&] {
    auto s = kb.once("domus_default_options", {Value::atom("load"), Var{"O"}});
    if (!s || (*s)["O"].as_list().size() != 7) state.SkipWithError("unexpected answer");
  });
}
BENCHMARK(BM_kb_typed_default_options);

// A map question of a planner that knows what it wants: one instance's pose (first-argument index).
void BM_kb_map_pose_1000(benchmark::State& state) {
  auto& kb = bench_kb();
  timed(state, [&] {
    auto s = kb.once("map_pose", {Value::atom("dining_table_137"), Var{"P"}, Var{"Yaw"}});
    if (!s || !(*s)["P"].is_point()) state.SkipWithError("no pose");
  });
}
BENCHMARK(BM_kb_map_pose_1000);

// "Where can I put the glass?" on the 1,000-instance map: the best answer of place_for/3 (which
// ranks every supporting surface first, so the first answer costs as much as all of them).
void BM_kb_place_for_1000(benchmark::State& state) {
  auto& kb = bench_kb();
  timed(state, [&] {
    auto s = kb.once("place_for", {Value::atom("glass"), Var{"S"}, Var{"P"}});
    if (!s || !(*s)["P"].is_point()) state.SkipWithError("no place");
  });
}
BENCHMARK(BM_kb_place_for_1000)->Iterations(30)->Unit(benchmark::kMillisecond);

// place_for/3 keeps a place index (each surface's flatness, plane and free region) that the
// first iteration above builds and the others rank from. The benchmarks below time the first
// question after a change: before each timed round trip (not timed) the robot perceives an
// empty observation (view(none): nothing is missed, the 1,000 instances stay as they are),
// which changes the map's generation but no instance.
//  - after_perceive: from the pose of the last observation;
//  - after_move: from alternately 0.5 m beside it, so every surface's spot (the deepest cell
//    nearest the robot) is chosen again. The last iteration is back at the first pose.
// One timed place_for round trip per iteration, each after the untimed observation goal
// observe(i) (i = 0, 1, ...).
template <class Observe>
void place_after(benchmark::State& state, Observe&& observe) {
  auto& kb = bench_kb();
  std::vector<double> us;
  int i = 0;
  for (auto _ : state) {
    state.PauseTiming();
    kb.ask(observe(i++));
    state.ResumeTiming();
    const auto t0 = Clock::now();
    auto s = kb.once("place_for", {Value::atom("glass"), Var{"S"}, Var{"P"}});
    us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    if (!s || !(*s)["P"].is_point()) state.SkipWithError("no place");
  }
  report(state, us);
}

void place_after_empty_perceive(benchmark::State& state, bool move) {
  place_after(state, [&](int i) {
    const double x = 108.0 + ((move && (state.max_iterations - i) % 2 == 0) ? 0.5 : 0.0);
    return "perceive(recognition(scene([1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1], identity, [], []), []), "
           "[1,0,0," + std::to_string(x) + ", 0,1,0,180.0, 0,0,1,0, 0,0,0,1], [view(none)])";
  });
}
void BM_kb_place_for_1000_after_perceive(benchmark::State& state) { place_after_empty_perceive(state, false); }
BENCHMARK(BM_kb_place_for_1000_after_perceive)->Iterations(30)->Unit(benchmark::kMillisecond);
void BM_kb_place_for_1000_after_move(benchmark::State& state) { place_after_empty_perceive(state, true); }
BENCHMARK(BM_kb_place_for_1000_after_move)->Iterations(30)->Unit(benchmark::kMillisecond);

// The first question after an observation that saw furniture: before each timed round trip
// (not timed) the robot perceives office1 again, with its cloud, from the pose of one of the
// 250 earlier observations, so that its four instances are matched and their surfaces stored
// anew; the question then re-ranks those four surfaces (their distance transforms) and ranks
// the 1,000 from the index. The poses cycle through the 250, so each observation moves the
// robot 12 m or more.
void BM_kb_place_for_1000_after_seeing(benchmark::State& state) {
  place_after(state, [](int i) {
    const int k = (i * 37) % 250;
    const double x = (k % 16) * 12.0, y = (k / 16) * 12.0;
    return "user:bench_office1(C, Rec), perceive(Rec, [1,0,0," + std::to_string(x) + ", 0,1,0," +
           std::to_string(y) + ", 0,0,1,0, 0,0,0,1], [cloud(C)])";
  });
}
BENCHMARK(BM_kb_place_for_1000_after_seeing)->Iterations(30)->Unit(benchmark::kMillisecond);

// ---------------------------------------------------------------- through the service
class Connection {
 public:
  explicit Connection(int port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (fd_ < 0 || ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0)
      throw std::runtime_error("cannot connect to the service");
    int one = 1;
    ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  }
  ~Connection() {
    if (fd_ >= 0) ::close(fd_);
  }
  // POST /ask; returns the status code and the body.
  int ask(const std::string& body_json, std::string& body) {
    const std::string req = "POST /ask HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                            "Content-Length: " + std::to_string(body_json.size()) + "\r\n\r\n" + body_json;
    if (::send(fd_, req.data(), req.size(), 0) != static_cast<ssize_t>(req.size())) return -1;
    std::string head;
    std::size_t end;
    while ((end = buf_.find("\r\n\r\n")) == std::string::npos)
      if (!fill()) return -1;
    head = buf_.substr(0, end);
    buf_.erase(0, end + 4);
    const int status = std::atoi(head.c_str() + head.find(' ') + 1);
    std::size_t len = 0;
    for (const char* key : {"Content-Length: ", "content-length: "})
      if (auto k = head.find(key); k != std::string::npos) len = std::stoul(head.substr(k + std::strlen(key)));
    while (buf_.size() < len)
      if (!fill()) return -1;
    body = buf_.substr(0, len);
    buf_.erase(0, len);
    return status;
  }

 private:
  bool fill() {
    char tmp[65536];
    const ssize_t n = ::recv(fd_, tmp, sizeof tmp, 0);
    if (n <= 0) return false;
    buf_.append(tmp, static_cast<std::size_t>(n));
    return true;
  }
  int fd_ = -1;
  std::string buf_;
};

int service_port() {
  static int port = [] {
    auto& kb = bench_kb();
    kb.load_file(kb.prolog_dir() + "/domus_serve.pl");
    kb.load_file(kb.prolog_dir() + "/domus_kb_serve.pl");  // the KB's questions, as `domus serve`
    auto s = kb.once("domus_serve:domus_serve([port(P), workers(2)])");
    return static_cast<int>((*s)["P"].as_integer());
  }();
  return port;
}

void BM_service_place_for_1000(benchmark::State& state) {
  Connection c(service_port());
  std::string body;
  timed(state, [&] {
    if (c.ask("{\"query\": \"place_for(glass, S, P)\"}", body) != 200 || body.find("\"P\"") == std::string::npos)
      state.SkipWithError(("bad reply: " + body).c_str());
  });
}
BENCHMARK(BM_service_place_for_1000)->Iterations(30)->Unit(benchmark::kMillisecond);

void BM_service_map_pose_1000(benchmark::State& state) {
  Connection c(service_port());
  std::string body;
  timed(state, [&] {
    if (c.ask("{\"query\": \"map_pose(dining_table_137, P, Yaw)\"}", body) != 200 ||
        body.find("\"Yaw\"") == std::string::npos)
      state.SkipWithError(("bad reply: " + body).c_str());
  });
}
BENCHMARK(BM_service_map_pose_1000);

void BM_service_default_options(benchmark::State& state) {
  Connection c(service_port());
  std::string body;
  timed(state, [&] {
    if (c.ask("{\"query\": \"domus_default_options(load, O)\"}", body) != 200)
      state.SkipWithError(("bad reply: " + body).c_str());
  });
}
BENCHMARK(BM_service_default_options);

}  // namespace
