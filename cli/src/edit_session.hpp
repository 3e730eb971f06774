// The scene `animcurve edit` holds: its channel objects as the scene format writes them, each
// built into channels and drawn as the view's page draws them, the edits the page sends, and
// saving by the rules of -o (docs/editor.md, "The API"). Requests and responses are JSON text;
// the HTTP layer (edit_server.hpp) only routes them.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include <animcurve/io/scene.hpp>

namespace animcurve::cli {

struct EditSessionOptions {
  std::string scene;                   // SCENE: the file read and, for a scene file, saved
  GltfOptions gltf;                    // --animation
  std::optional<std::string> save_as;  // --save-as NEW.json: where saves go instead
  bool force = false;                  // a read-only file may be replaced
};

// A response: an HTTP status and a JSON body.
struct EditResponse {
  int status = 200;
  std::string body;
};

class EditSession {
 public:
  // Reads SCENE (a missing file starts an empty scene, created by the first save); nothing
  // after the errors went to stderr.
  static std::unique_ptr<EditSession> open(const EditSessionOptions& options);
  ~EditSession();
  EditSession(const EditSession&) = delete;
  EditSession& operator=(const EditSession&) = delete;

  // GET /api/scene, POST /api/reload.
  EditResponse scene();
  EditResponse reload();
  // POST /api/edit: {"revision": N, "ops": [...]}.
  EditResponse edit(std::string_view body);
  // POST /api/values: {"t": [...]}.
  EditResponse values(std::string_view body);
  // POST /api/save: `if_match` is the If-Match header ("" when absent).
  EditResponse save(std::string_view body, std::string_view if_match);

  // Where saves go (for the start-up line).
  const std::string& target() const;

  struct State;

 private:
  explicit EditSession(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace animcurve::cli
