// `animcurve edit`'s server, run as the real command on temporary copies of the samples and
// spoken to over HTTP: the token, Host and Origin checks, the size limit, edits validated and
// located as the loader locates errors, the engine's values against `animcurve eval`, and
// saving (atomic, the old file kept as FILE~, refused when the file changed on disk, when it is
// read-only, and for files that are not scenes unless --save-as), and the stop on SIGTERM.
#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <regex>
#include <thread>

#include <animcurve/engine/number.hpp>

#include "cli_run.hpp"

namespace animcurve::cli_test {
namespace {

using nlohmann::json;

// A running `animcurve edit`: its address and token from the line it prints, stopped (and
// its exit status kept) by stop() or at destruction.
class Editor {
 public:
  explicit Editor(std::vector<std::string> args) {
    int out[2];
    if (::pipe(out) != 0) ADD_FAILURE() << "pipe failed";
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(out[1], 1);
      ::close(out[0]);
      ::close(out[1]);
      std::vector<char*> argv;
      std::string cli = ANIMCURVE_CLI, edit = "edit";
      argv.push_back(cli.data());
      argv.push_back(edit.data());
      for (std::string& a : args) argv.push_back(a.data());
      std::string no_browser = "--no-browser";
      argv.push_back(no_browser.data());
      argv.push_back(nullptr);
      ::execv(cli.c_str(), argv.data());
      ::_exit(127);
    }
    ::close(out[1]);
    out_ = ::fdopen(out[0], "r");
    char line[512];
    if (out_ && std::fgets(line, sizeof line, out_)) first_line_ = line;
    static const std::regex address(R"(^editing .* at http://127\.0\.0\.1:(\d+)/#token=([0-9a-f]{32})\n$)");
    std::smatch m;
    if (std::regex_match(first_line_, m, address)) {
      port_ = std::stoi(m[1]);
      token_ = m[2];
    }
  }
  ~Editor() { stop(); }
  Editor(const Editor&) = delete;
  Editor& operator=(const Editor&) = delete;

  bool started() const { return port_ > 0; }
  const std::string& first_line() const { return first_line_; }
  int port() const { return port_; }
  const std::string& token() const { return token_; }

  // SIGTERM, then the exit status (-1 when it did not exit normally) and the rest of stdout.
  int stop() {
    if (pid_ <= 0) return status_;
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    status_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    char line[512];
    while (out_ && std::fgets(line, sizeof line, out_)) rest_ += line;
    if (out_) std::fclose(out_);
    out_ = nullptr;
    return status_;
  }
  const std::string& rest() const { return rest_; }
  pid_t pid() const { return pid_; }

  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(30, 0);
    return c;
  }
  httplib::Headers auth() const { return {{"X-Animcurve-Token", token_}}; }

  json get(const std::string& path, int expect = 200) const {
    auto c = client();
    auto r = c.Get(path.c_str(), auth());
    EXPECT_TRUE(r) << path;
    if (!r) return {};
    EXPECT_EQ(r->status, expect) << path << ": " << r->body;
    return json::parse(r->body, nullptr, false);
  }
  json post(const std::string& path, const json& body, int expect = 200,
            httplib::Headers extra = {}) const {
    auto c = client();
    httplib::Headers h = auth();
    h.insert(extra.begin(), extra.end());
    auto r = c.Post(path.c_str(), h, body.dump(), "application/json");
    EXPECT_TRUE(r) << path;
    if (!r) return {};
    EXPECT_EQ(r->status, expect) << path << ": " << r->body;
    return json::parse(r->body, nullptr, false);
  }

 private:
  pid_t pid_ = -1;
  FILE* out_ = nullptr;
  std::string first_line_, rest_;
  int port_ = 0, status_ = -1;
  std::string token_;
};

std::string copy_sample(const TempDir& dir, const std::string& name) {
  const std::string path = dir / name;
  std::filesystem::copy_file(kSamples + name, path);
  return path;
}

// `animcurve eval FILE --times T --format json`: each entry's values at the times.
json eval_json(const std::string& file, const std::vector<double>& times) {
  std::string list;
  for (double t : times) list += (list.empty() ? "" : ",") + format_number(t);
  const CliRun r = run_cli({"eval", file, "--times", list, "--format", "json"});
  EXPECT_EQ(r.exit, 0) << r.err;
  return json::parse(r.out, nullptr, false);
}

TEST(EditServer, ListensOnLoopbackWithATokenAndStopsOnSigtermWithStatusZero) {
  TempDir dir;
  const std::string scene = copy_sample(dir, "walk_cycle.json");
  Editor editor({scene});
  ASSERT_TRUE(editor.started()) << editor.first_line();
  const json s = editor.get("/api/scene");
  EXPECT_EQ(s["file"], scene);
  EXPECT_EQ(editor.stop(), 0);
  EXPECT_NE(editor.rest().find("stopped"), std::string::npos) << editor.rest();
  // Nothing but the scene: no temporary file, no backup (nothing was saved).
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"walk_cycle.json"});
}

TEST(EditServer, EveryApiRequestNeedsTheTokenAndTheServersOwnHostAndOrigin) {
  TempDir dir;
  Editor editor({copy_sample(dir, "walk_cycle.json")});
  ASSERT_TRUE(editor.started()) << editor.first_line();
  auto c = editor.client();
  const std::string port = std::to_string(editor.port());
  auto status = [&](const char* path, httplib::Headers h) {
    auto r = c.Get(path, h);
    return r ? r->status : -1;
  };
  // The page itself holds no data and needs no token; the API does.
  EXPECT_EQ(status("/", {}), 200);
  EXPECT_EQ(status("/api/scene", {}), 403);
  EXPECT_EQ(status("/api/scene", {{"X-Animcurve-Token", std::string(32, '0')}}), 403);
  EXPECT_EQ(status("/api/scene", editor.auth()), 200);
  // DNS rebinding: another name for this address.
  httplib::Headers rebound = editor.auth();
  rebound.emplace("Host", "attacker.example:" + port);
  EXPECT_EQ(status("/api/scene", rebound), 403);
  EXPECT_EQ(status("/", {{"Host", "attacker.example:" + port}}), 403);
  // A cross-site request, token or not.
  httplib::Headers foreign = editor.auth();
  foreign.emplace("Origin", "http://attacker.example");
  EXPECT_EQ(status("/api/scene", foreign), 403);
  httplib::Headers own = editor.auth();
  own.emplace("Origin", "http://127.0.0.1:" + port);
  EXPECT_EQ(status("/api/scene", own), 200);
  httplib::Headers other_port = editor.auth();
  other_port.emplace("Origin", "http://127.0.0.1:1");
  EXPECT_EQ(status("/api/scene", other_port), 403);
  // A form post (not JSON) is refused even with the token.
  auto form = c.Post("/api/save", editor.auth(), "a=b", "application/x-www-form-urlencoded");
  ASSERT_TRUE(form);
  EXPECT_EQ(form->status, 403);
  // A body over the loader's file limit.
  auto big = c.Post("/api/edit", editor.auth(), std::string((16u << 20) + 1, ' '),
                    "application/json");
  ASSERT_TRUE(big);
  EXPECT_EQ(big->status, 413);
  // Anything else is not there.
  EXPECT_EQ(status("/etc/passwd", editor.auth()), 404);
  EXPECT_EQ(status("/api/../walk_cycle.json", editor.auth()), 404);
}

TEST(EditServer, EditsAreValidatedByTheLoaderAndLocatedInTheDocument) {
  TempDir dir;
  const std::string scene = copy_sample(dir, "dcc_curves.json");
  const std::string original = read_text(scene);
  Editor editor({scene});
  ASSERT_TRUE(editor.started()) << editor.first_line();
  const json s = editor.get("/api/scene");
  const std::uint64_t revision = s["revision"];
  const json objects = s["objects"];
  ASSERT_GE(objects.size(), 2u);
  json channel = objects[1]["channel"];
  const std::string other_name = objects[0]["channel"]["name"];

  auto refused = [&](json changed, const std::string& pointer, const std::string& words) {
    const json r = editor.post(
        "/api/edit", {{"revision", revision}, {"ops", {{{"op", "set"}, {"index", 1}, {"channel", changed}}}}},
        422);
    ASSERT_TRUE(r.contains("errors")) << r.dump();
    EXPECT_EQ(r["errors"][0]["pointer"], pointer) << r.dump();
    EXPECT_NE(r["errors"][0]["message"].get<std::string>().find(words), std::string::npos)
        << r.dump();
  };
  json bad = channel;
  bad["keys"][1]["t"] = "NaN";
  refused(bad, "/channels/1/keys/1/t", "number");
  bad = channel;
  bad["name"] = "";
  refused(bad, "/channels/1/name", "non-empty");
  bad = channel;
  bad["name"] = other_name;
  refused(bad, "/channels/1/name", "unique");
  bad = channel;
  bad["keys"][0]["out"] = {{"slope", 1.0}, {"width", -1.0}};
  refused(bad, "/channels/1/keys/0/out/width", "");
  bad = channel;
  bad["keys"][1]["t"] = bad["keys"][0]["t"];
  refused(bad, "/channels/1/keys/1/t", "strictly increasing");

  // Requests of the wrong shape are the client's errors, not the server's.
  editor.post("/api/edit", {{"revision", revision}, {"ops", {{{"op", 5}}}}}, 400);
  editor.post("/api/edit", {{"revision", revision}, {"ops", {{{"op", "rename"}}}}}, 422);
  editor.post("/api/edit", {{"revision", revision}, {"ops", {{{"op", "delete"}, {"index", 99}}}}}, 422);
  editor.post("/api/save", {{"overwrite", "yes"}}, 400);
  editor.post("/api/values", {{"t", {"soon"}}}, 422);

  // Nothing changed: the revision is the same, and an edit of it still goes through.
  EXPECT_EQ(editor.get("/api/scene")["revision"], revision);
  const json ok = editor.post(
      "/api/edit", {{"revision", revision}, {"ops", {{{"op", "set"}, {"index", 1}, {"channel", channel}}}}});
  EXPECT_EQ(ok["revision"], revision + 1);
  // A page that has not seen that edit is told so.
  editor.post("/api/edit", {{"revision", revision}, {"ops", json::array()}}, 409);
  // Nothing was saved.
  EXPECT_EQ(read_text(scene), original);
}

TEST(EditServer, ValuesAreWhatEvalPrintsQuaternionsNormalised) {
  TempDir dir;
  for (const char* name : {"tracks.json", "curve_gallery.json", "walk_cycle.json"}) {
    const std::string scene = copy_sample(dir, name);
    Editor editor({scene});
    ASSERT_TRUE(editor.started()) << editor.first_line();
    std::vector<double> times;
    for (int k = -10; k <= 80; ++k) times.push_back(k * 0.0937);
    times.push_back(1.0);
    times.push_back(2.0);
    const json got = editor.post("/api/values", {{"t", times}});
    const json want = eval_json(scene, times);
    // eval's entries: a channel each, a track one entry of arrays; the API's: every component.
    std::vector<std::vector<double>> columns;
    for (const json& entry : want["channels"]) {
      const json& values = entry["values"];
      if (entry.contains("type")) {
        const std::size_t n = values[0].size();
        for (std::size_t k = 0; k < n; ++k) {
          columns.emplace_back();
          for (const json& v : values) columns.back().push_back(v[k]);
        }
      } else {
        columns.emplace_back(values.get<std::vector<double>>());
      }
    }
    ASSERT_EQ(got["values"].size(), columns.size()) << name;
    for (std::size_t c = 0; c < columns.size(); ++c) {
      for (std::size_t j = 0; j < times.size(); ++j) {
        EXPECT_EQ(got["values"][c][j].get<double>(), columns[c][j])
            << name << " column " << c << " at t = " << times[j];
      }
    }
  }
}

TEST(EditServer, ASaveWritesTheCanonicalSceneAndKeepsTheOldFileBesideIt) {
  TempDir dir;
  const std::string scene = copy_sample(dir, "dcc_curves.json");
  const std::string original = read_text(scene);
  const json before = eval_json(scene, {0.25, 1.3, 3.1});
  Editor editor({scene});
  ASSERT_TRUE(editor.started()) << editor.first_line();
  const json s = editor.get("/api/scene");
  // A key inserted at t keeps the value there: it is the curve's value at t.
  const json r = editor.post("/api/edit", {{"revision", s["revision"]},
                                           {"ops", {{{"op", "insert-key"}, {"index", 0}, {"t", 1.3}}}}});
  const auto& keys = r["objects"][0]["channel"]["keys"];
  bool found = false;
  for (const json& k : keys) found = found || k["t"] == 1.3;
  EXPECT_TRUE(found) << keys.dump();
  const json saved = editor.post("/api/save", json::object(), 200, {{"If-Match", s["version"]}});
  EXPECT_NE(saved["version"], s["version"]);
  EXPECT_EQ(read_text(scene + "~"), original);
  const SceneLoad load = load_scene_file(scene);
  ASSERT_TRUE(load.ok());
  EXPECT_EQ(read_text(scene), save_scene(*load.scene));  // the canonical text
  const json after = eval_json(scene, {0.25, 1.3, 3.1});
  EXPECT_EQ(after["channels"][0]["values"][1], before["channels"][0]["values"][1]);
  for (std::size_t c = 1; c < before["channels"].size(); ++c)
    EXPECT_EQ(after["channels"][c], before["channels"][c]);
  // The next save needs the new version.
  editor.post("/api/save", json::object(), 409, {{"If-Match", s["version"]}});
  editor.post("/api/save", json::object(), 200, {{"If-Match", saved["version"]}});
}

TEST(EditServer, ASaveIsRefusedWhenTheFileChangedOnDiskAndTheFileIsLeftAlone) {
  TempDir dir;
  const std::string scene = copy_sample(dir, "walk_cycle.json");
  Editor editor({scene});
  ASSERT_TRUE(editor.started()) << editor.first_line();
  const json s = editor.get("/api/scene");
  const std::string theirs = read_text(kSamples + "pendulum.json");
  write_text(scene, theirs);  // another editor, a git checkout
  const json r = editor.post("/api/save", json::object(), 409, {{"If-Match", s["version"]}});
  EXPECT_EQ(r["conflict"], "disk");
  EXPECT_EQ(read_text(scene), theirs);
  EXPECT_FALSE(std::filesystem::exists(scene + "~"));
  // Overwriting is what the page offers next: it keeps their file as the backup.
  editor.post("/api/save", {{"overwrite", true}}, 200, {{"If-Match", s["version"]}});
  EXPECT_EQ(read_text(scene + "~"), theirs);
  EXPECT_TRUE(load_scene_file(scene).ok());
}

TEST(EditServer, AReadOnlyFileIsRefusedUnlessForce) {
  TempDir dir;
  const std::string scene = copy_sample(dir, "pendulum.json");
  const std::string original = read_text(scene);
  ASSERT_EQ(::chmod(scene.c_str(), 0444), 0);
  {
    Editor editor({scene});
    ASSERT_TRUE(editor.started()) << editor.first_line();
    const json s = editor.get("/api/scene");
    const json r = editor.post("/api/save", json::object(), 403, {{"If-Match", s["version"]}});
    EXPECT_NE(r["error"].get<std::string>().find("--force"), std::string::npos);
    EXPECT_EQ(read_text(scene), original);
  }
  Editor forced({scene, "--force"});
  ASSERT_TRUE(forced.started());
  const json s = forced.get("/api/scene");
  forced.post("/api/save", json::object(), 200, {{"If-Match", s["version"]}});
  struct stat st {};
  ::stat(scene.c_str(), &st);
  EXPECT_EQ(st.st_mode & 0777, 0444u);  // the mode kept
}

TEST(EditServer, AFileThatIsNotASceneSavesOnlyAsANewSceneFile) {
  TempDir dir;
  const std::string glb = copy_sample(dir, "robot_arm.glb");
  const std::string original = read_text(glb);
  {
    Editor editor({glb});
    ASSERT_TRUE(editor.started()) << editor.first_line();
    const json s = editor.get("/api/scene");
    EXPECT_FALSE(s["saveable"].get<bool>());
    EXPECT_NE(s["note"].get<std::string>().find("--save-as"), std::string::npos);
    editor.post("/api/save", json::object(), 403, {{"If-Match", s["version"]}});
  }
  const std::string json_path = dir / "robot_arm.json";
  Editor editor({glb, "--save-as", json_path});
  ASSERT_TRUE(editor.started()) << editor.first_line();
  const json s = editor.get("/api/scene");
  EXPECT_TRUE(s["saveable"].get<bool>());
  editor.post("/api/save", json::object(), 200, {{"If-Match", s["version"]}});
  EXPECT_EQ(read_text(glb), original);
  std::vector<double> times;
  for (int k = 0; k <= 40; ++k) times.push_back(k * 0.1);
  EXPECT_EQ(eval_json(json_path, times)["channels"], eval_json(glb, times)["channels"]);
}

TEST(EditServer, AMissingSceneStartsEmptyAndTheFirstSaveCreatesIt) {
  TempDir dir;
  const std::string scene = dir / "new.json";
  Editor editor({scene});
  ASSERT_TRUE(editor.started()) << editor.first_line();
  const json s = editor.get("/api/scene");
  EXPECT_FALSE(s["exists"].get<bool>());
  EXPECT_TRUE(s["objects"].empty());
  EXPECT_FALSE(std::filesystem::exists(scene));
  // A bad duration is the loader's error at the scene's member.
  const json bad = editor.post("/api/edit", {{"revision", s["revision"]},
                                             {"ops", {{{"op", "scene"}, {"duration", -2}}}}},
                               422);
  EXPECT_EQ(bad["errors"][0]["pointer"], "/duration") << bad.dump();
  const json channel = {{"name", "ball.y"}, {"keys", {{{"t", 0}, {"v", 0}}, {{"t", 1}, {"v", 2}}}}};
  const json r = editor.post(
      "/api/edit", {{"revision", s["revision"]},
                    {"ops", {{{"op", "scene"}, {"duration", 2}, {"fps", 24}},
                             {{"op", "insert"}, {"index", 0}, {"channel", channel}}}}});
  EXPECT_EQ(r["objects"].size(), 1u);
  editor.post("/api/save", json::object(), 200, {{"If-Match", s["version"]}});
  const SceneLoad load = load_scene_file(scene);
  ASSERT_TRUE(load.ok());
  EXPECT_EQ(load.scene->duration, 2);
  EXPECT_EQ(load.scene->fps, 24);
  ASSERT_EQ(load.scene->channels.size(), 1u);
  EXPECT_EQ(load.scene->channels[0].name, "ball.y");
  EXPECT_FALSE(std::filesystem::exists(scene + "~"));
}

TEST(EditServer, SigtermDuringSavesLeavesTheOldOrTheNewSceneNeverAMix) {
  TempDir dir;
  const std::string scene = copy_sample(dir, "dcc_curves.json");
  Editor editor({scene});
  ASSERT_TRUE(editor.started()) << editor.first_line();
  const json s = editor.get("/api/scene");
  // Saves of two different scenes, one after the other, until the server stops.
  std::atomic<bool> stopped = false, done = false;
  std::atomic<int> saves = 0;
  std::thread saver([&] {
    auto c = editor.client();
    std::uint64_t revision = s["revision"];
    std::string version = s["version"];
    const json first = s["objects"][0]["channel"];
    for (int i = 0; !stopped; ++i) {
      json changed = first;
      changed["keys"][0]["v"] = i % 2 ? 1.5 : 2.5;
      httplib::Headers h = editor.auth();
      auto e = c.Post("/api/edit", h,
                      json{{"revision", revision},
                           {"ops", {{{"op", "set"}, {"index", 0}, {"channel", changed}}}}}
                          .dump(),
                      "application/json");
      if (!e || e->status != 200) break;
      revision = json::parse(e->body)["revision"];
      h.emplace("If-Match", version);
      auto r = c.Post("/api/save", h, "{}", "application/json");
      if (!r || r->status != 200) break;
      version = json::parse(r->body)["version"];
      ++saves;
    }
    done = true;
  });
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (saves < 3 && !done && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_GE(saves, 3) << "the saves failed before the stop";
  EXPECT_EQ(editor.stop(), 0);
  stopped = true;
  saver.join();
  const SceneLoad load = load_scene_file(scene);
  ASSERT_TRUE(load.ok()) << read_text(scene).substr(0, 200);
  ASSERT_FALSE(load.scene->channels[0].keys.empty());
  const double v = load.scene->channels[0].keys[0].v;
  EXPECT_TRUE(v == 1.5 || v == 2.5) << v;
  std::vector<std::string> names = dir.entries();
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"dcc_curves.json", "dcc_curves.json~"}));
}

TEST(EditServer, BadCommandLinesAreUsageErrors) {
  TempDir dir;
  const CliRun port = run_cli({"edit", copy_sample(dir, "walk_cycle.json"), "--port", "70000", "--no-browser"});
  EXPECT_EQ(port.exit, 2);
  EXPECT_NE(port.err.find("--port"), std::string::npos) << port.err;
  const CliRun missing = run_cli({"edit", dir / "nothing.glb", "--animation", "walk", "--no-browser"});
  EXPECT_EQ(missing.exit, 2);
  const CliRun bad = run_cli({"edit", kData + "../bad/bezier_unsorted_keys.json", "--no-browser"});
  EXPECT_EQ(bad.exit, 2);
}

}  // namespace
}  // namespace animcurve::cli_test
