// `animcurve edit`: an HTTP server on a loopback address serving the editor's page and its API
// (edit_session.hpp), every request checked for the server's own Host and Origin and every API
// request for the token printed at start (docs/editor.md, "Safety").
#include "edit_command.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <random>
#include <set>
#include <thread>

#include <httplib.h>

#include <animcurve/plot/view.hpp>

#include "cli.hpp"
#include "edit_session.hpp"

extern char** environ;

namespace animcurve::cli {

namespace {

// The token: 128 random bits as hex.
std::string make_token() {
  std::random_device device;
  std::string token;
  static constexpr char kHex[] = "0123456789abcdef";
  for (int i = 0; i < 8; ++i) {
    const unsigned v = device();
    for (int nibble = 0; nibble < 4; ++nibble) token += kHex[(v >> (4 * nibble)) & 15u];
  }
  return token;
}

// Compares without stopping at the first difference.
bool same_secret(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

bool is_loopback(const std::string& host) {
  return host == "127.0.0.1" || host == "localhost" || host == "::1" ||
         host.rfind("127.", 0) == 0;
}

// How a URL names the host: IPv6 addresses in brackets.
std::string url_host(const std::string& host) {
  return host.find(':') != std::string::npos ? "[" + host + "]" : host;
}

// Opens the page in the desktop's browser where there is one; never fails the command.
void open_browser(const std::string& url) {
  if (std::getenv("DISPLAY") == nullptr && std::getenv("WAYLAND_DISPLAY") == nullptr) return;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  std::string program = "xdg-open";
  std::array<char*, 3> argv = {program.data(), const_cast<char*>(url.c_str()), nullptr};
  pid_t pid = 0;
  if (posix_spawnp(&pid, "xdg-open", &actions, nullptr, argv.data(), environ) == 0) {
    // Reaped by a thread of its own, so that it never lingers as a zombie.
    std::thread([pid] {
      int status = 0;
      ::waitpid(pid, &status, 0);
    }).detach();
  }
  posix_spawn_file_actions_destroy(&actions);
}

void json_reply(httplib::Response& res, const EditResponse& r) {
  res.status = r.status;
  res.set_content(r.body, "application/json");
}

// Runs one API call: a request of the wrong shape (a member of the wrong JSON type) is the
// client's error, answered 400; an output error of a save, 500. Nothing changed in either case.
template <class Call>
void api(httplib::Response& res, Call&& call) {
  try {
    json_reply(res, call());
  } catch (const std::bad_alloc&) {
    json_reply(res, {500, "{\"error\":\"out of memory: nothing was changed\"}"});
  } catch (const OutputStopped&) {
    json_reply(res, {500, "{\"error\":\"writing the file failed (the terminal says why): the "
                          "file on disk is the one before\"}"});
  } catch (const std::exception& e) {
    json_reply(res, {400, "{\"error\":" + json_string(std::string("bad request: ") + e.what()) +
                              "}"});
  }
}

}  // namespace

int bind_edit_server(httplib::Server& server, const std::string& host, int port) {
  // Each response at once: with Nagle's algorithm the body of a response on a kept-alive
  // connection waits for the client's delayed acknowledgement of its headers (40 ms). Set
  // before the listening socket is made: its accepted connections inherit it.
  server.set_tcp_nodelay(true);
  // A page's requests reuse its few connections (cpp-httplib's default closes one after five
  // requests, and the next edit then waits for a new connection); each idle kept-alive
  // connection holds one of the server's threads, so there are enough for a few tabs.
  server.set_keep_alive_max_count(std::numeric_limits<std::size_t>::max());
  server.new_task_queue = [] { return new httplib::ThreadPool(24); };
  // SO_REUSEADDR (a port is free again at once after a stop), without cpp-httplib's default
  // SO_REUSEPORT, with which a second editor on a port in use would share it with the first
  // (the kernel splitting their requests between them) instead of being refused.
  server.set_socket_options([](socket_t s) {
    const int yes = 1;
    ::setsockopt(s, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  if (port == 0) return std::max(0, server.bind_to_any_port(host));
  return server.bind_to_port(host, port) ? port : 0;
}

int run_edit(const EditCommandOptions& o) {
  if (o.port < 0 || o.port > 65535) {
    print_error("--port " + std::to_string(o.port) + " is not a port (0 to 65535; 0: a free one)");
    return kExitInvalid;
  }
  if (o.host == "0.0.0.0" || o.host == "::" || o.host.empty()) {
    print_error("--host " + (o.host.empty() ? std::string("\"\"") : o.host) +
                " is every address: give the one address the editor is reached at (requests "
                "must name it as their Host)");
    return kExitInvalid;
  }
  if (o.save_as && (o.save_as->empty() || *o.save_as == "-")) {
    print_error("--save-as needs a file name");
    return kExitInvalid;
  }
  EditSessionOptions so;
  so.scene = o.scene;
  so.gltf = o.gltf;
  so.save_as = o.save_as;
  so.force = o.force;
  std::unique_ptr<EditSession> session = EditSession::open(so);
  if (!session) return kExitInvalid;

  // SIGINT, SIGTERM and SIGHUP are taken by this thread alone (sigwait below), in every
  // thread blocked before the server starts its own: a stop waits for the request in hand, so
  // that a save is either done or not begun.
  sigset_t stops;
  sigemptyset(&stops);
  sigaddset(&stops, SIGINT);
  sigaddset(&stops, SIGTERM);
  sigaddset(&stops, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &stops, nullptr);

  httplib::Server server;
  const int port = bind_edit_server(server, o.host, o.port);
  if (port == 0) {
    print_error(o.port == 0 ? "cannot listen on " + o.host +
                                  ": no free port (or not an address of this machine)"
                            : "cannot listen on " + o.host + " port " + std::to_string(o.port) +
                                  " (in use, or not an address of this machine)");
    return kExitInvalid;
  }
  const std::string token = make_token();
  const std::string authority = url_host(o.host) + ":" + std::to_string(port);
  // The names a request may give the server by: the address it listens on, and for a
  // loopback address the loopback names.
  std::set<std::string> hosts = {authority};
  if (is_loopback(o.host)) {
    for (const char* name : {"127.0.0.1", "localhost", "[::1]"})
      hosts.insert(std::string(name) + ":" + std::to_string(port));
  }
  const std::string page = view_page_html("{\"editor\":true}", PageMode::editor);

  server.set_payload_max_length(LoadLimits{}.max_file_bytes);
  server.set_pre_routing_handler([&](const httplib::Request& req, httplib::Response& res) {
    auto refuse = [&](const std::string& why) {
      json_reply(res, {403, "{\"error\":" + json_string(why) + "}"});
      return httplib::Server::HandlerResponse::Handled;
    };
    // DNS rebinding: a page of another site that resolves its name to this address names that
    // site in Host.
    if (!hosts.count(req.get_header_value("Host")))
      return refuse("this server answers only to its own address (Host " + authority + ")");
    // A request another site's page makes names that site as its Origin.
    if (req.has_header("Origin") && !hosts.count([&] {
          const std::string origin = req.get_header_value("Origin");
          return origin.rfind("http://", 0) == 0 ? origin.substr(7) : std::string("-");
        }()))
      return refuse("requests from other sites are refused (Origin " +
                    req.get_header_value("Origin") + ")");
    if (req.path.rfind("/api/", 0) == 0 &&
        !same_secret(req.get_header_value("X-Animcurve-Token"), token))
      return refuse("the request lacks the token this server printed at start");
    if (req.method == "POST" && req.path.rfind("/api/", 0) == 0 &&
        req.get_header_value("Content-Type").rfind("application/json", 0) != 0)
      return refuse("API requests are application/json");
    // No compression: on a loopback connection it only costs time (cpp-httplib as Debian builds
    // it compresses with brotli at its slowest quality whenever the browser accepts it, 0.25 s
    // per edit's response), so the server answers as if no encoding were accepted.
    const_cast<httplib::Request&>(req).headers.erase("Accept-Encoding");
    res.set_header("Cache-Control", "no-store");
    res.set_header("X-Content-Type-Options", "nosniff");
    return httplib::Server::HandlerResponse::Unhandled;
  });
  server.Get("/", [&](const httplib::Request&, httplib::Response& res) {
    res.set_header("Content-Security-Policy",
                   "default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; "
                   "connect-src 'self'; img-src data:; frame-ancestors 'none'");
    res.set_content(page, "text/html; charset=utf-8");
  });
  server.Get("/api/scene", [&](const httplib::Request&, httplib::Response& res) {
    api(res, [&] { return session->scene(); });
  });
  server.Post("/api/reload", [&](const httplib::Request&, httplib::Response& res) {
    api(res, [&] { return session->reload(); });
  });
  server.Post("/api/edit", [&](const httplib::Request& req, httplib::Response& res) {
    api(res, [&] { return session->edit(req.body); });
  });
  server.Post("/api/values", [&](const httplib::Request& req, httplib::Response& res) {
    api(res, [&] { return session->values(req.body); });
  });
  server.Post("/api/save", [&](const httplib::Request& req, httplib::Response& res) {
    api(res, [&] { return session->save(req.body, req.get_header_value("If-Match")); });
  });
  server.set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (!res.body.empty()) return;
    const char* what = res.status == 413   ? "the request is larger than the scene limit (16 MiB)"
                       : res.status == 404 ? "no such page or API"
                                           : "the request was refused";
    res.set_content("{\"error\":" + json_string(what) + "}", "application/json");
  });
  server.set_exception_handler(
      [](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
        res.status = 500;
        res.set_content("{\"error\":\"internal error (out of memory?): nothing was changed\"}",
                        "application/json");
      });

  std::thread serving([&] { server.listen_after_bind(); });
  // Listening before the address is printed (and before a stop could come too early for it).
  while (!server.is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  const std::string url = "http://" + authority + "/#token=" + token;
  std::cout << "editing " << file_label(o.scene) << " at " << url << std::endl;
  if (session->target() != o.scene) std::cout << "saves go to " << session->target() << std::endl;
  std::cout << "stop with Ctrl-C" << std::endl;
  if (!o.no_browser) open_browser(url);

  int sig = 0;
  sigwait(&stops, &sig);
  server.stop();
  serving.join();
  std::cout << "stopped" << std::endl;
  return kExitOk;
}

}  // namespace animcurve::cli
