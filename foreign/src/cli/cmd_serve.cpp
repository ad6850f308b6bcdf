// `domus serve`: the JSON service of prolog/domus_serve.pl, run inside this process through the
// embedded knowledge base (libdomus_kb): the HTTP server's threads are Prolog threads of the same
// SWI-Prolog that `domus` starts, so the service sees exactly the KB the other commands load.
// The knowledge base's service hooks (prolog/domus_kb_serve.pl: the world map, the queries, the
// whitelist of questions, /map and /perceive) are loaded before any --load file.
#include <pthread.h>
#include <signal.h>

#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "command.hpp"
#include "kb_support.hpp"

namespace domus::cli {
namespace {

const char* sigabbrev(int sig) { return sig == SIGTERM ? "SIGTERM" : sig == SIGINT ? "SIGINT" : "SIGHUP"; }

using domus::kb::Value;

class ServeCommand : public Command {
 public:
  CLI::App* setup(CLI::App& app) override {
    auto* sub = app.add_subcommand(
        "serve", "Answer the knowledge base's questions over HTTP (POST /ask, POST /perceive, GET /map, GET /health)");
    sub->add_option("--port", port_, "TCP port (0: any free one, printed on the first line)")
        ->check(CLI::Range(0, 65535))
        ->capture_default_str();
    sub->add_option("--host", host_, "Address to bind to (0.0.0.0: every interface)")->capture_default_str();
    sub->add_option("--map", map_, "World map journal to attach first (created if missing; POST /perceive updates it)");
    sub->add_option("--load", files_, "Extra Prolog file to load after the knowledge base (repeatable)");
    sub->add_option("--workers", workers_, "Requests answered at once [threads]")
        ->check(CLI::Range(1, 256))
        ->capture_default_str();
    sub->add_option("--time-limit", time_limit_s_, "Longest run of one query [s]")
        ->check(CLI::Validator(
            [](const std::string& v) -> std::string {
              const double d = std::strtod(v.c_str(), nullptr);
              return d > 0 && d <= 1e6 ? "" : "must be in (0, 1e6] s, not " + v;
            },
            ""))
        ->capture_default_str();
    sub->add_option("--max-solutions", max_solutions_, "Most solutions in one answer")
        ->check(CLI::Range(1, 1000000))
        ->capture_default_str();
    sub->add_option("--max-body", max_body_bytes_, "Largest /ask request body [bytes]")
        ->check(CLI::Range(16L, 1L << 30))
        ->capture_default_str();
    sub->add_option("--max-upload", max_upload_bytes_, "Largest /perceive upload [bytes]")
        ->check(CLI::Range(16L, 1L << 34))
        ->capture_default_str();
    sub->footer(
        "Example:\n  domus serve --port 8080 &\n"
        "  curl -s --data-binary @data/pcl/office1.pcd 'http://127.0.0.1:8080/perceive?format=pcd'\n"
        "  curl -s -d '{\"query\": \"place_for(glass, S, P)\"}' http://127.0.0.1:8080/ask\n"
        "Only goals of the questions declared with domus_serve:question/1 are answered (others: 403).\n"
        "Exit codes: 0 stopped by SIGTERM, SIGINT or SIGHUP (the map detached), 1 the service did not start\n"
        "(the port taken, a bad --map or --load file) or the map could not be detached, 2 usage error.");
    return sub;
  }

  int run() override {
    // SIGTERM, SIGINT and SIGHUP are taken by this thread (sigwait below), blocked in every
    // thread before the first one is created (they inherit the mask): a stop detaches the map
    // (its journal synced, its lock removed) instead of ending the process where it stands.
    sigset_t stop;
    sigemptyset(&stop);
    for (int sig : {SIGTERM, SIGINT, SIGHUP}) sigaddset(&stop, sig);
    pthread_sigmask(SIG_BLOCK, &stop, nullptr);
    auto& kb = cli_knowledge_base({});
    kb.load_file(kb.prolog_dir() + "/domus_serve.pl");
    kb.load_file(kb.prolog_dir() + "/domus_kb_serve.pl");
    for (const auto& f : files_) kb.load_file(f);
    std::vector<Value> opts = {
        Value::compound("port", {port_ == 0 ? Value(domus::kb::Var{"Port"}) : Value(port_)}),
        Value::compound("host", {Value::atom(host_)}),
        Value::compound("workers", {Value(workers_)}),
        Value::compound("time_limit", {Value(time_limit_s_)}),
        Value::compound("max_solutions", {Value(max_solutions_)}),
        Value::compound("max_body", {Value(max_body_bytes_)}),
        Value::compound("max_upload", {Value(max_upload_bytes_)})};
    if (!map_.empty()) opts.push_back(Value::compound("map", {Value::atom(map_)}));
    auto started = kb.once("domus_serve:domus_serve", {Value::list(opts)});
    if (!started) return fail("the service did not start", 1);
    const long port = port_ == 0 ? static_cast<long>((*started)["Port"].as_integer()) : port_;
    std::cout << "domus serve: listening on http://" << host_ << ":" << port << "/" << std::endl;
    int sig = 0;
    while (sigwait(&stop, &sig) != 0) {
    }  // the server runs in Prolog threads meanwhile
    std::cerr << "domus serve: stopping (" << sigabbrev(sig) << ")" << std::endl;
    int code = 0;
    if (!map_.empty()) {
      try {
        kb.once("domus_map:map_detach");
      } catch (const std::exception& e) {  // a full disk, an I/O error: said, and exit 1
        std::cerr << "domus: error: detaching the map " << map_ << ": " << e.what() << std::endl;
        code = 1;
      }
    }
    std::cout.flush();
    // Not a return: the knowledge base's teardown would wait for the HTTP threads, which may be
    // in the middle of a request; the sockets close with the process.
    std::_Exit(code);
  }

 private:
  int port_ = 8080;
  std::string host_ = "127.0.0.1";
  std::string map_;
  std::vector<std::string> files_;
  int workers_ = 8;
  double time_limit_s_ = 5.0;
  int max_solutions_ = 100;
  long max_body_bytes_ = 65536;
  long max_upload_bytes_ = 64L << 20;
};

}  // namespace

DOMUS_REGISTER_COMMAND(ServeCommand);

}  // namespace domus::cli
