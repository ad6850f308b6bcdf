// `domus serve` as a separate process, from a client's side that plunit cannot take: clients
// that reset their connection (SO_LINGER 0), with the server's SIGPIPE at its default action, as
// a shell starts it. (A server started from SWI-Prolog inherits SWI's ignored SIGPIPE, so the
// plunit suite of the service, tests/prolog/test_serve.plt, could not see this.)
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>

namespace {

// A `domus serve --port 0` child with SIGPIPE at SIG_DFL (and `--map map` when given); its port
// from its first line.
class Server {
 public:
  explicit Server(const std::string& map = "") {
    int out[2];
    if (::pipe(out) != 0) return;
    pid_ = ::fork();
    if (pid_ == 0) {
      ::signal(SIGPIPE, SIG_DFL);
      ::dup2(out[1], 1);
      ::close(out[0]);
      ::close(out[1]);
      if (map.empty())
        ::execl(DOMUS_CLI, DOMUS_CLI, "serve", "--port", "0", static_cast<char*>(nullptr));
      else
        ::execl(DOMUS_CLI, DOMUS_CLI, "serve", "--port", "0", "--map", map.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ::close(out[1]);
    std::string line;
    char c;
    while (::read(out[0], &c, 1) == 1 && c != '\n') line += c;
    ::close(out[0]);
    const auto at = line.find("127.0.0.1:");
    if (at != std::string::npos) port_ = std::atoi(line.c_str() + at + 10);
  }
  ~Server() {
    if (pid_ > 0 && !exited_) {
      ::kill(pid_, SIGTERM);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  int port() const { return port_; }
  pid_t pid() const { return pid_; }
  // Waits for the child's end: how it ended.
  std::string wait() {
    int status = 0;
    ::waitpid(pid_, &status, 0);
    exited_ = true;
    return WIFSIGNALED(status) ? "killed by signal " + std::to_string(WTERMSIG(status))
                               : "exited with " + std::to_string(WEXITSTATUS(status));
  }
  // Whether the child still runs; if it ended, how (for the message).
  bool running(std::string& how) {
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == 0) return true;
    exited_ = true;
    how = WIFSIGNALED(status) ? "killed by signal " + std::to_string(WTERMSIG(status))
                              : "exited with " + std::to_string(WEXITSTATUS(status));
    return false;
  }

 private:
  pid_t pid_ = -1;
  int port_ = 0;
  bool exited_ = false;
};

int connect_to(int port) {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(s, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(s);
    return -1;
  }
  return s;
}

// Sends `request` and closes at once with SO_LINGER 0: the server's reply meets a reset.
void send_and_reset(int port, const std::string& request) {
  const int s = connect_to(port);
  ASSERT_GE(s, 0);
  ASSERT_EQ(::send(s, request.data(), request.size(), 0), static_cast<ssize_t>(request.size()));
  std::this_thread::sleep_for(std::chrono::microseconds(500));
  linger l{1, 0};
  ::setsockopt(s, SOL_SOCKET, SO_LINGER, &l, sizeof l);
  ::close(s);
}

std::string exchange(int port, const std::string& request) {
  const int s = connect_to(port);
  if (s < 0) return "";
  ::send(s, request.data(), request.size(), 0);
  std::string reply;
  char buf[4096];
  for (ssize_t n; (n = ::recv(s, buf, sizeof buf, 0)) > 0;) reply.append(buf, static_cast<std::size_t>(n));
  ::close(s);
  return reply;
}

}  // namespace

TEST(ServeCli, ClientsThatResetTheirConnectionLeaveTheServiceRunning) {
  Server server;
  ASSERT_GT(server.port(), 0) << "no port on domus serve's first line";
  const std::string health = "GET /health HTTP/1.1\r\nHost: x\r\n\r\n";
  const std::string ask = "POST /ask HTTP/1.1\r\nHost: x\r\nContent-Length: 43\r\n\r\n"
                          "{\"query\": \"domus_default_options(load, O)\"}";
  for (int i = 0; i < 3; ++i) {
    send_and_reset(server.port(), health);
    send_and_reset(server.port(), ask);
    send_and_reset(server.port(), "GET /map HTTP/1.1\r\nHost: x\r\n\r\n");
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  std::string how;
  ASSERT_TRUE(server.running(how)) << "domus serve " << how;
  const std::string reply = exchange(server.port(), "GET /health HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(reply.rfind("HTTP/1.1 200", 0), 0u) << reply;
  EXPECT_NE(reply.find("\"status\":\"ok\""), std::string::npos) << reply;
}

// Stopped as a service manager or a terminal stops it, the service detaches its map: the
// journal's lock is removed (it stayed after a SIGTERM, naming a pid a later process could get).
TEST(ServeCli, SigtermAndSigintDetachTheMapAndExitZero) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("domus_serve_stop_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (int sig : {SIGTERM, SIGINT}) {
    const std::string map = (dir / ("m" + std::to_string(sig) + ".map")).string();
    Server server(map);
    ASSERT_GT(server.port(), 0) << "no port on domus serve's first line";
    EXPECT_TRUE(fs::exists(map + ".lock"));
    const std::string reply = exchange(server.port(), "GET /map HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
    EXPECT_EQ(reply.rfind("HTTP/1.1 200", 0), 0u) << reply;
    ::kill(server.pid(), sig);
    EXPECT_EQ(server.wait(), "exited with 0") << "signal " << sig;
    EXPECT_FALSE(fs::exists(map + ".lock")) << "signal " << sig;
  }
  fs::remove_all(dir);
}
