// The editor's server's connections (bind_edit_server): Nagle's algorithm off on every
// connection it accepts, so that a response is never held back waiting for the client's
// delayed acknowledgement, and one kept-alive connection answering any number of requests.
// Checked on the sockets themselves, in this process, never by timing.
#include <gtest/gtest.h>
#include <httplib.h>

#include <arpa/inet.h>
#include <dirent.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "edit_command.hpp"

namespace animcurve::cli_test {
namespace {

// The local port of socket fd, or -1 when it is not an IPv4 socket.
int local_port(int fd) {
  sockaddr_in a{};
  socklen_t n = sizeof a;
  if (::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n) != 0 || a.sin_family != AF_INET)
    return -1;
  return ntohs(a.sin_port);
}

// This process's sockets on `port` that are not listening: the server's ends of the
// connections it accepted.
std::vector<int> accepted_sockets(int port) {
  std::vector<int> out;
  DIR* dir = ::opendir("/proc/self/fd");
  if (!dir) return out;
  while (const dirent* e = ::readdir(dir)) {
    const int fd = std::atoi(e->d_name);
    if (fd <= 2 || local_port(fd) != port) continue;
    int listening = 0;
    socklen_t n = sizeof listening;
    if (::getsockopt(fd, SOL_SOCKET, SO_ACCEPTCONN, &listening, &n) == 0 && !listening)
      out.push_back(fd);
  }
  ::closedir(dir);
  return out;
}

// One HTTP/1.1 exchange on a connected socket: the whole response (headers and the body its
// Content-Length gives).
std::string round_trip(int fd, const std::string& request) {
  EXPECT_EQ(::send(fd, request.data(), request.size(), 0), static_cast<ssize_t>(request.size()));
  std::string in;
  char buffer[4096];
  for (;;) {
    const std::size_t head = in.find("\r\n\r\n");
    if (head != std::string::npos) {
      const std::size_t at = in.find("Content-Length: ");
      const std::size_t length = at == std::string::npos ? 0 : std::stoul(in.substr(at + 16));
      if (in.size() >= head + 4 + length) return in;
    }
    const ssize_t got = ::recv(fd, buffer, sizeof buffer, 0);
    if (got <= 0) return in;
    in.append(buffer, static_cast<std::size_t>(got));
  }
}

TEST(EditServerSockets, AcceptedConnectionsHaveNagleOffAndServeManyRequestsEach) {
  httplib::Server server;
  const int port = cli::bind_edit_server(server, "127.0.0.1", 0);
  ASSERT_GT(port, 0);
  server.Get("/ping", [](const httplib::Request&, httplib::Response& res) {
    res.set_content("pong", "text/plain");
  });
  std::thread serving([&] { server.listen_after_bind(); });
  while (!server.is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));

  const int client = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(client, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(port));
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::connect(client, reinterpret_cast<const sockaddr*>(&to), sizeof to), 0);

  // cpp-httplib's default closes a connection after its fifth request.
  for (int i = 0; i < 20; ++i) {
    const std::string response =
        round_trip(client, "GET /ping HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) + "\r\n\r\n");
    ASSERT_NE(response.find("\r\n\r\npong"), std::string::npos) << "request " << i << ": " << response;
    EXPECT_EQ(response.find("Connection: close"), std::string::npos) << "request " << i;
  }

  const std::vector<int> accepted = accepted_sockets(port);
  EXPECT_EQ(accepted.size(), 1u) << "one connection, kept alive";
  for (int fd : accepted) {
    int nodelay = 0;
    socklen_t n = sizeof nodelay;
    ASSERT_EQ(::getsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &nodelay, &n), 0);
    EXPECT_NE(nodelay, 0) << "Nagle's algorithm is on for an accepted connection";
  }
  ::close(client);
  server.stop();
  serving.join();
}

TEST(EditServerSockets, APortInUseIsRefusedWithZero) {
  httplib::Server first, second;
  const int port = cli::bind_edit_server(first, "127.0.0.1", 0);
  ASSERT_GT(port, 0);
  EXPECT_EQ(cli::bind_edit_server(second, "127.0.0.1", port), 0);
  EXPECT_EQ(cli::bind_edit_server(second, "192.0.2.1", 0), 0) << "not an address of this machine";
}

}  // namespace
}  // namespace animcurve::cli_test
