// Running the real `animcurve` binary (ANIMCURVE_CLI) from the CLI tests: arguments, optional
// standard input, captured stdout/stderr and exit status; plus the helpers the tests share
// (scene loading through the library, CSV parsing, an XML well-formedness check).
#pragma once

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <animcurve/io/scene.hpp>

namespace animcurve::cli_test {

inline const std::string kSource = ANIMCURVE_SOURCE_DIR;
inline const std::string kSamples = kSource + "/samples/";
inline const std::string kData = kSource + "/tests/data/cli/";

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// A fresh directory per test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "animcurve-cli-XXXXXX");
    std::vector<char> name(pattern.begin(), pattern.end());
    name.push_back('\0');
    if (::mkdtemp(name.data()) == nullptr) ADD_FAILURE() << "mkdtemp failed";
    path_ = name.data();
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(path_)) {
      names.push_back(e.path().filename().string());
    }
    return names;
  }

 private:
  std::filesystem::path path_;
};

struct CliRun {
  int exit = -1;
  std::string out, err;
  double seconds = 0;
};

inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs animcurve with `args`; `input` is fed to standard input when given. A hang is cut off
// by timeout(1) after a generous limit and shows up as exit 124.
inline CliRun run_cli(const std::vector<std::string>& args, const std::string* input = nullptr) {
  TempDir io;
  std::string command = "timeout 60 " + shell_quote(ANIMCURVE_CLI);
  for (const std::string& a : args) command += " " + shell_quote(a);
  if (input) {
    write_text(io / "stdin", *input);
    command += " <" + shell_quote(io / "stdin");
  } else {
    command += " </dev/null";
  }
  command += " >" + shell_quote(io / "stdout") + " 2>" + shell_quote(io / "stderr");
  const auto start = std::chrono::steady_clock::now();
  const int status = std::system(command.c_str());
  CliRun r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.exit = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = read_text(io / "stdout");
  r.err = read_text(io / "stderr");
  return r;
}

inline CliRun run_cli_input(const std::vector<std::string>& args, const std::string& input) {
  return run_cli(args, &input);
}

// The scene and its channels loaded through the library, the reference for every value check.
struct Reference {
  Scene scene;
  std::vector<Channel> channels;
};
inline Reference load_reference(const std::string& path) {
  SceneLoad load = load_scene_file(path);
  EXPECT_TRUE(load.ok()) << path;
  if (!load.ok()) return {};
  SceneChannels built = build_channels(*load.scene, path);
  EXPECT_TRUE(built.ok()) << path;
  return {*load.scene, std::move(built.channels)};
}

inline const Channel* find_channel(const Reference& r, const std::string& name) {
  for (const Channel& c : r.channels) {
    if (c.name() == name) return &c;
  }
  return nullptr;
}

// The sampler computes in float: agreement within a few float steps of the channel's scale
// (or of the value itself, far out on a cycle-offset).
inline double float_tolerance(const Channel& c, double value) {
  double scale = std::max(1.0, std::abs(value));
  for (glm::dvec2 p : c.points()) scale = std::max(scale, std::abs(p.y));
  return 2e-5 * scale;
}

// RFC 4180 fields: quoted fields may hold commas and doubled quotes.
inline std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows(1);
  std::string field;
  bool quoted = false, in_row = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
      in_row = true;
    } else if (c == ',') {
      rows.back().push_back(field);
      field.clear();
      in_row = true;
    } else if (c == '\n') {
      rows.back().push_back(field);
      field.clear();
      rows.emplace_back();
      in_row = false;
    } else {
      field += c;
      in_row = true;
    }
  }
  if (in_row) rows.back().push_back(field);
  if (rows.back().empty()) rows.pop_back();
  return rows;
}

inline double to_number(const std::string& s) {
  std::size_t used = 0;
  const double v = std::stod(s, &used);
  EXPECT_EQ(used, s.size()) << "not a number: " << s;
  return v;
}

// A small XML well-formedness checker (elements nest and match, attributes are quoted and
// unique, entities are known, one root element); returns the element names in document order,
// or an error text in `error`.
struct XmlElement {
  std::string name;
  std::vector<std::pair<std::string, std::string>> attributes;
  std::string attribute(const std::string& key) const {
    for (const auto& [k, v] : attributes) {
      if (k == key) return v;
    }
    return {};
  }
};
inline std::vector<XmlElement> check_xml(const std::string& text, std::string& error) {
  std::vector<XmlElement> elements;
  std::vector<std::string> open;
  std::size_t i = 0, roots = 0;
  auto fail = [&](const std::string& why) {
    error = why + " at byte " + std::to_string(i);
    return elements;
  };
  auto is_name = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == ':' ||
           c == '.';
  };
  auto check_entities = [&](const std::string& s) {
    for (std::size_t k = s.find('&'); k != std::string::npos; k = s.find('&', k + 1)) {
      const std::size_t semi = s.find(';', k);
      if (semi == std::string::npos) return false;
      const std::string entity = s.substr(k + 1, semi - k - 1);
      if (entity != "amp" && entity != "lt" && entity != "gt" && entity != "quot" &&
          entity != "apos" && (entity.empty() || entity[0] != '#')) {
        return false;
      }
    }
    return true;
  };
  while (i < text.size()) {
    if (text[i] != '<') {
      const std::size_t next = text.find('<', i);
      const std::string chunk = text.substr(i, next - i);
      if (open.empty() && chunk.find_first_not_of(" \t\r\n") != std::string::npos) {
        return fail("text outside the root element");
      }
      if (!check_entities(chunk)) return fail("bad entity in text");
      i = next == std::string::npos ? text.size() : next;
      continue;
    }
    if (text.compare(i, 4, "<!--") == 0) {
      const std::size_t end = text.find("-->", i);
      if (end == std::string::npos) return fail("unterminated comment");
      i = end + 3;
      continue;
    }
    if (text.compare(i, 2, "<?") == 0) {
      const std::size_t end = text.find("?>", i);
      if (end == std::string::npos) return fail("unterminated processing instruction");
      i = end + 2;
      continue;
    }
    if (text.compare(i, 2, "</") == 0) {
      std::size_t k = i + 2;
      while (k < text.size() && is_name(text[k])) ++k;
      const std::string name = text.substr(i + 2, k - i - 2);
      while (k < text.size() && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
      if (k >= text.size() || text[k] != '>') return fail("bad end tag");
      if (open.empty() || open.back() != name) return fail("mismatched </" + name + ">");
      open.pop_back();
      i = k + 1;
      continue;
    }
    std::size_t k = i + 1;
    while (k < text.size() && is_name(text[k])) ++k;
    XmlElement e;
    e.name = text.substr(i + 1, k - i - 1);
    if (e.name.empty()) return fail("empty tag name");
    if (open.empty() && ++roots > 1) return fail("second root element");
    bool self_closing = false;
    for (;;) {
      while (k < text.size() && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
      if (k >= text.size()) return fail("unterminated tag");
      if (text[k] == '>') {
        ++k;
        break;
      }
      if (text.compare(k, 2, "/>") == 0) {
        self_closing = true;
        k += 2;
        break;
      }
      const std::size_t name_start = k;
      while (k < text.size() && is_name(text[k])) ++k;
      const std::string key = text.substr(name_start, k - name_start);
      if (key.empty() || k >= text.size() || text[k] != '=') return fail("bad attribute");
      ++k;
      if (k >= text.size() || (text[k] != '"' && text[k] != '\'')) {
        return fail("unquoted attribute " + key);
      }
      const char quote = text[k];
      const std::size_t end = text.find(quote, k + 1);
      if (end == std::string::npos) return fail("unterminated attribute " + key);
      const std::string value = text.substr(k + 1, end - k - 1);
      if (value.find('<') != std::string::npos || !check_entities(value)) {
        return fail("bad attribute value " + key);
      }
      if (!e.attribute(key).empty()) return fail("duplicate attribute " + key);
      e.attributes.emplace_back(key, value);
      k = end + 1;
    }
    elements.push_back(e);
    if (!self_closing) open.push_back(e.name);
    i = k;
  }
  if (!open.empty()) return fail("unclosed <" + open.back() + ">");
  if (roots != 1) return fail("no root element");
  error.clear();
  return elements;
}

}  // namespace animcurve::cli_test
