// Query round trips through the embedded knowledge base (libdomus_kb) and through the JSON
// service (domus_serve on loopback, one kept-alive HTTP/1.1 connection). Each iteration is one
// round trip, timed on its own; the counters p50_us and p99_us are the median and the 99th
// percentile of those times [microseconds].
//
// The map query: until the world map's place_for/3 is merged, `bench_place(S, P)` stands in for
// it: a rule over 1,000 seeded random furniture instances (bench_furniture/5) that picks the best
// supporting surface (height 0.4..1.2 m, area >= 0.1 m^2, flat) by distance and area, as
// place_for ranks them — one answer, a surface id and a point.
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
    auto* k = new KnowledgeBase();
    k->ask(
        "set_random(seed(42)), "
        "forall(between(1, 1000, I), "
        "  ( atom_concat(f, I, Id), "
        "    random_member(C, [dining_table, chair, couch, centre_table, bed, chest_of_drawers]), "
        "    X is random_float * 20 - 10, Y is random_float * 20 - 10, Z is random_float * 1.5, "
        "    A is random_float * 1.2, D is random_float * 0.04, "
        "    assertz(bench_furniture(Id, C, point(X, Y, Z), A, D)) ))");
    k->ask(
        "assertz((bench_place(S, P) :- "
        "  aggregate_all(min(Cost, S0-P0), "
        "    ( bench_furniture(S0, _, P0, A, D), P0 = point(X, Y, Z), "
        "      Z >= 0.4, Z =< 1.2, A >= 0.1, D =< 0.02, Cost is sqrt(X*X + Y*Y) - A ), "
        "    min(_, S-P))))");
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

void BM_kb_place_1000(benchmark::State& state) {
  auto& kb = bench_kb();
  timed(state, [&] {
    auto s = kb.once("bench_place(S, P)");
    if (!s || !(*s)["P"].is_point()) state.SkipWithError("no place");
  });
}
BENCHMARK(BM_kb_place_1000);

void BM_kb_place_1000_text_and_json(benchmark::State& state) {
  auto& kb = bench_kb();
  timed(state, [&] { benchmark::DoNotOptimize(domus::kb::to_json(kb.ask("bench_place(S, P)"))); });
}
BENCHMARK(BM_kb_place_1000_text_and_json);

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
    kb.ask("assertz(domus_serve:question(bench_place(_, _)))");
    auto s = kb.once("domus_serve:domus_serve([port(P), workers(2)])");
    return static_cast<int>((*s)["P"].as_integer());
  }();
  return port;
}

void BM_service_place_1000(benchmark::State& state) {
  Connection c(service_port());
  std::string body;
  timed(state, [&] {
    if (c.ask("{\"query\": \"bench_place(S, P)\"}", body) != 200 || body.find("\"P\"") == std::string::npos)
      state.SkipWithError(("bad reply: " + body).c_str());
  });
}
BENCHMARK(BM_service_place_1000);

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
