// Internal to io/: collects located SceneErrors up to LoadLimits::max_errors, shared by the
// loader and build_channels so both stop the same way and print only valid UTF-8.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <animcurve/io/scene.hpp>

namespace animcurve::detail {

// `text` with every byte that is not part of valid UTF-8, and every control character, shown
// as \xHH: messages quote raw input (a parser's last token), and a terminal or a JSON report
// must never receive broken UTF-8.
std::string printable(std::string_view text);

// The length of the valid UTF-8 sequence starting at s[i], or 0 when it is not one (overlong
// forms, surrogates and code points above U+10FFFF are invalid too).
std::size_t utf8_sequence(std::string_view s, std::size_t i);

class ErrorSink {
 public:
  ErrorSink(std::vector<SceneError>& errors, std::string_view file, std::size_t max_errors)
      : errors_(errors), file_(file), max_errors_(max_errors == 0 ? 1 : max_errors) {}

  // An error at a JSON pointer ("" for the whole file).
  void at(ErrorKind kind, std::string_view pointer, std::string_view message);
  // An error of the text at a line and column (a syntax error, the nesting limit).
  void at_line(ErrorKind kind, std::size_t line, std::size_t column, std::string_view message);
  // True once max_errors were reported: callers stop looking for more.
  bool stopped() const { return stopped_; }
  // Errors reported through this sink, counting those dropped after the stop.
  std::size_t count() const { return count_; }

 private:
  bool admit();

  std::vector<SceneError>& errors_;
  std::string file_;
  std::size_t max_errors_;
  std::size_t count_ = 0;
  bool stopped_ = false;
};

}  // namespace animcurve::detail
