// The JSON tree of a scene file, the loader's first pass: a SAX handler builds it, because
// nlohmann's parser is iterative (nesting costs no stack) and the handler refuses to open a
// container deeper than LoadLimits::max_depth; syntax errors and numbers that overflow to
// infinity arrive at parse_error with a byte offset, turned into line and column here.
#include "json_tree.hpp"

#include <exception>
#include <utility>

namespace animcurve::detail {
namespace {

using nlohmann::json;

struct TextPosition {
  std::size_t line = 1;
  std::size_t column = 1;
};

// Line and column (1-based; the column counts code points) of the byte at `offset`.
TextPosition position_of(std::string_view text, std::size_t offset) {
  offset = std::min(offset, text.size());
  TextPosition p;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++p.line;
      line_start = i + 1;
    }
  }
  for (std::size_t i = line_start; i < offset; ++i) {
    if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) ++p.column;
  }
  return p;
}

// The offset of the first '[' or '{' nested deeper than max_depth (strings skipped). Only
// called after the parser stopped there, so the text before it is valid JSON.
std::size_t first_too_deep(std::string_view text, std::size_t max_depth) {
  std::size_t depth = 0;
  bool in_string = false;
  bool escaped = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth) return i;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return text.size();
}

std::string escape_token(std::string_view token) {
  std::string out;
  for (const char c : token) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

// nlohmann quotes the token it stopped in ("last read: '...'"), which for an unterminated
// string is the rest of the file: keep only its end, next to the error.
std::string shorten_last_read(std::string message) {
  constexpr std::size_t kKept = 40;
  const std::string_view open = "last read: '";
  const std::size_t from = message.find(open);
  if (from == std::string::npos) return message;
  const std::size_t begin = from + open.size();
  std::size_t end = message.find("'; ", begin);
  if (end == std::string::npos) end = message.rfind('\'');
  if (end == std::string::npos || end < begin || end - begin <= kKept) return message;
  std::size_t cut = end - kKept;
  while (cut < end && (static_cast<unsigned char>(message[cut]) & 0xC0) == 0x80) ++cut;
  message.replace(begin, cut - begin, "...");
  return message;
}

class TreeBuilder final : public nlohmann::json_sax<json> {
 public:
  TreeBuilder(json& root, std::size_t max_depth) : root(root), max_depth_(max_depth) {}
  TreeBuilder(const TreeBuilder&) = delete;
  TreeBuilder& operator=(const TreeBuilder&) = delete;
  struct SyntaxError {
    std::size_t offset = 0;  // of the byte the parser stopped at
    std::string message;
  };

  json& root;
  bool too_deep = false;
  std::optional<SyntaxError> syntax;
  std::vector<Duplicate> duplicates;  // members that appeared twice in their object

  bool null() override { return add(json(nullptr)); }
  bool boolean(bool b) override { return add(json(b)); }
  bool number_integer(number_integer_t v) override { return add(json(v)); }
  bool number_unsigned(number_unsigned_t v) override { return add(json(v)); }
  bool number_float(number_float_t v, const string_t& /*text*/) override { return add(json(v)); }
  bool string(string_t& s) override { return add(json(std::move(s))); }
  bool binary(binary_t& b) override { return add(json::binary(b)); }  // not in JSON text
  bool start_object(std::size_t /*elements*/) override { return open(json::object()); }
  bool start_array(std::size_t /*elements*/) override { return open(json::array()); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }

  bool key(string_t& k) override {
    Level& top = stack_.back();
    if (top.value->contains(k)) duplicates.push_back({child(pointer_of_top(), k), k});
    top.key = std::move(k);
    return true;
  }

  bool parse_error(std::size_t position, const std::string& last_token,
                   const json::exception& ex) override {
    // nlohmann's position counts the bytes read, the offending one included; an overflowing
    // number is reported after its last digit, so step back to where it starts.
    SyntaxError e;
    e.offset = position > 0 ? position - 1 : 0;
    if (ex.id == 406) {
      e.offset = position >= last_token.size() ? position - last_token.size() : 0;
      e.message = "number " + last_token +
                  " overflows to infinity; numbers must be finite (at most about 1.8e308)";
    } else {
      // Drop the "[json.exception.parse_error.101] parse error at line 1, column 5: "
      // prefix: the place is reported by our own line and column.
      std::string what = ex.what();
      const std::size_t column = what.find(", column ");
      const std::size_t colon =
          column == std::string::npos ? what.find("] ") : what.find(": ", column);
      if (colon != std::string::npos) what.erase(0, colon + 2);
      e.message = shorten_last_read(std::move(what));
    }
    syntax = std::move(e);
    return false;
  }

 private:
  struct Level {
    json* value;
    std::string key;  // objects: the member being read
  };

  json* place(json&& v) {
    if (stack_.empty()) {
      root = std::move(v);
      return &root;
    }
    Level& top = stack_.back();
    if (top.value->is_array()) {
      top.value->push_back(std::move(v));
      return &top.value->back();
    }
    json& slot = (*top.value)[top.key];
    slot = std::move(v);
    return &slot;
  }
  bool add(json&& v) {
    place(std::move(v));
    return true;
  }
  bool open(json&& v) {
    if (stack_.size() >= max_depth_) {
      too_deep = true;
      return false;
    }
    stack_.push_back({place(std::move(v)), {}});
    return true;
  }
  bool close() {
    stack_.pop_back();
    return true;
  }
  std::string pointer_of_top() const {
    std::string p;
    for (std::size_t i = 1; i < stack_.size(); ++i) {
      const Level& parent = stack_[i - 1];
      p = parent.value->is_array() ? child(p, parent.value->size() - 1) : child(p, parent.key);
    }
    return p;
  }

  std::size_t max_depth_;
  std::vector<Level> stack_;
};

// A UTF-16 byte order mark: the file would otherwise get a puzzling "invalid literal". (A
// UTF-8 one, which editors write, is skipped before this.)
std::optional<std::string> encoding_problem(std::string_view text) {
  if (text.starts_with("\xFF\xFE") || text.starts_with("\xFE\xFF")) {
    return "the file starts with a UTF-16 byte order mark; scenes must be UTF-8";
  }
  return std::nullopt;
}

// What people write in JSON-like files that JSON has not, named instead of nlohmann's
// "invalid literal" / "unexpected '}'": a comment at the byte the parser stopped at, or a
// comma right before the closing bracket it stopped at. The text before `offset` parsed, so
// the last non-blank byte before it is a token, never inside a string. `offset` moves to
// the start of the comment or to the comma.
std::optional<std::string> json_extension(std::string_view text, std::size_t& offset) {
  if (offset >= text.size()) return std::nullopt;
  const char c = text[offset];
  if (c == '/' && offset + 1 < text.size() &&
      (text[offset + 1] == '/' || text[offset + 1] == '*')) {
    return "a comment: JSON has no comments (the scene format is JSON)";
  }
  if (c == '/' && offset > 0 && text[offset - 1] == '/') {
    --offset;
    return "a comment: JSON has no comments (the scene format is JSON)";
  }
  if (c == '}' || c == ']') {
    const std::size_t before = text.find_last_not_of(" \t\r\n", offset == 0 ? 0 : offset - 1);
    if (offset > 0 && before != std::string_view::npos && text[before] == ',') {
      offset = before;
      return std::string("a trailing comma before '") + c + "': JSON allows none";
    }
  }
  return std::nullopt;
}

// The length of a UTF-8 byte order mark at the start of `text`, skipped: editors write one.
std::size_t bom_length(std::string_view text) { return text.starts_with("\xEF\xBB\xBF") ? 3 : 0; }

}  // namespace

std::string child(const std::string& pointer, std::string_view key) {
  return pointer + "/" + escape_token(key);
}
std::string child(const std::string& pointer, std::size_t index) {
  return pointer + "/" + std::to_string(index);
}

// A value as quoted in a message: short values in full, long ones abbreviated.
std::string describe(const json& v) {
  constexpr std::size_t kShown = 40;
  const auto dump = [](const json& j) {
    return j.dump(-1, ' ', false, json::error_handler_t::replace);
  };
  switch (v.type()) {
    case json::value_t::string: {
      const auto& s = v.get_ref<const std::string&>();
      if (s.size() <= kShown) return dump(v);
      std::size_t cut = kShown;
      while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;
      std::string shown = dump(json(s.substr(0, cut)));
      shown.insert(shown.size() - 1, "...");
      return shown + " (a string of " + std::to_string(s.size()) + " bytes)";
    }
    case json::value_t::array:
    case json::value_t::object: {
      if (v.empty()) return v.is_array() ? "an empty array" : "an empty object";
      std::string text = dump(v);
      if (text.size() <= kShown) return text;
      return (v.is_array() ? "an array of " : "an object of ") + std::to_string(v.size()) +
             (v.size() == 1 ? " element" : " elements");
    }
    default: return dump(v);
  }
}

std::string file_too_large(std::size_t limit) {
  return "the file is larger than the limit of " + std::to_string(limit) +
         " bytes (LoadLimits::max_file_bytes)";
}

// nlohmann's destructor flattens a container onto a heap-allocated stack, which throws (and
// terminates) when memory ran out while the tree was built. Taking the tree apart from its
// deepest last element needs no memory; the depth is at most LoadLimits::max_depth.
JsonTree::~JsonTree() {
  while (root.is_structured() && !root.empty()) {
    json* parent = &root;
    for (;;) {
      json& last = parent->is_array() ? parent->back() : std::prev(parent->end()).value();
      if (!last.is_structured() || last.empty()) break;
      parent = &last;
    }
    if (parent->is_array()) {
      parent->erase(parent->size() - 1);
    } else {
      parent->erase(std::prev(parent->end()));
    }
  }
}

bool parse_json_tree(std::string_view text, const LoadLimits& limits, ErrorSink& sink,
                     JsonTree& tree) {
  if (text.size() > limits.max_file_bytes) {
    sink.at(ErrorKind::limit, "", file_too_large(limits.max_file_bytes));
    return false;
  }
  text.remove_prefix(bom_length(text));
  if (const auto problem = encoding_problem(text)) {
    sink.at_line(ErrorKind::syntax, 1, 1, *problem);
    return false;
  }
  // nlohmann takes a NUL byte for the end of the input and would ignore what follows.
  if (const std::size_t nul = text.find('\0'); nul != std::string_view::npos) {
    const TextPosition p = position_of(text, nul);
    sink.at_line(ErrorKind::syntax, p.line, p.column,
                 "the file contains a NUL byte: it is binary data, not UTF-8 JSON text");
    return false;
  }
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos) {
    sink.at_line(ErrorKind::syntax, 1, 1,
                 "the file is empty; expected a scene object {\"animcurve\": 1, ...}");
    return false;
  }
  TreeBuilder builder(tree.root, limits.max_depth);
  if (!json::sax_parse(text.begin(), text.end(), &builder)) {
    if (builder.syntax) {
      std::size_t offset = builder.syntax->offset;
      const auto extension = json_extension(text, offset);
      const TextPosition p = position_of(text, offset);
      sink.at_line(ErrorKind::syntax, p.line, p.column,
                   extension ? *extension : builder.syntax->message);
    } else if (builder.too_deep) {
      const TextPosition p = position_of(text, first_too_deep(text, limits.max_depth));
      sink.at_line(ErrorKind::limit, p.line, p.column,
                   "nesting deeper than " + std::to_string(limits.max_depth) +
                       " levels (LoadLimits::max_depth)");
    } else {
      sink.at(ErrorKind::syntax, "", "the JSON parser stopped without saying why");
    }
    return false;
  }
  for (const Duplicate& d : builder.duplicates) {
    sink.at(ErrorKind::duplicate, d.pointer,
            "duplicate member " + describe(json(d.key)) +
                "; each member may appear only once in an object");
  }
  return true;
}

}  // namespace animcurve::detail
