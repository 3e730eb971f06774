// `animcurve edit`: the graph editor in the browser, served from a local HTTP server
// (docs/editor.md).
#pragma once

#include <optional>
#include <string>

#include <animcurve/io/scene.hpp>

namespace httplib {
class Server;
}

namespace animcurve::cli {

struct EditCommandOptions {
  std::string scene;
  GltfOptions gltf;
  int port = 0;                        // 0: a free port
  std::string host = "127.0.0.1";      // the address the server listens on
  bool no_browser = false;             // do not open the page in a browser
  bool force = false;                  // a save may replace a read-only file
  std::optional<std::string> save_as;  // saves go to this new scene file instead
};

// Binds the editor's server to host:port (port 0: a free one) with the settings each of its
// connections has (docs/editor.md, "Tests and figures"): Nagle's algorithm off, a kept-alive
// connection reused for any number of requests, threads for a few tabs' connections, and no
// port shared with another server. The port, or 0 when it cannot listen there.
int bind_edit_server(httplib::Server& server, const std::string& host, int port);

// Serves the editor until SIGINT or SIGTERM (exit 0); exit 2 when the scene cannot be read or
// the server cannot listen.
int run_edit(const EditCommandOptions& options);

}  // namespace animcurve::cli
