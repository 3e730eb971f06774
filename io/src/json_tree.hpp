// Internal to io/: the loader's first pass. Scene text becomes a JSON tree, with every
// problem of the text itself (encoding, NUL bytes, syntax with line and column, nesting
// depth, size, duplicate members) reported on the sink; the validator (load.cpp) then reads
// the tree into channel specs.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include <animcurve/io/scene.hpp>

#include "error_sink.hpp"

namespace animcurve::detail {

// A parsed tree. Its destructor takes the tree apart without allocating, so running out of
// memory while a tree was built cannot throw again while it is destroyed.
struct JsonTree {
  JsonTree() = default;
  JsonTree(const JsonTree&) = delete;
  JsonTree& operator=(const JsonTree&) = delete;
  ~JsonTree();
  nlohmann::json root;
};

// A member that appeared twice in its object.
struct Duplicate {
  std::string pointer;
  std::string key;
};

// Parses `text` into `tree`; false after reporting why it could not. Duplicate members are
// reported too (and the tree is still returned, with the last value of each).
bool parse_json_tree(std::string_view text, const LoadLimits& limits, ErrorSink& sink,
                     JsonTree& tree);

// JSON pointers: `pointer` followed by a member name (escaped as RFC 6901 says) or an index.
std::string child(const std::string& pointer, std::string_view key);
std::string child(const std::string& pointer, std::size_t index);

// A value as quoted in a message: short values in full, long ones abbreviated.
std::string describe(const nlohmann::json& v);

// "the file is larger than the limit of N bytes (LoadLimits::max_file_bytes)".
std::string file_too_large(std::size_t limit);

}  // namespace animcurve::detail
