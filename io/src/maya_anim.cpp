// Maya's .anim files (animImportExport's ASCII format): the reader (maya_anim.hpp, through
// load_scene_file) and the writer (animcurve/io/maya_anim.hpp). docs/interop.md, "Maya .anim",
// says where each convention comes from:
//  - a key's tangent (x, y) has x in seconds and y in the curve's internal unit (cm, radians, or
//    the value itself); the Bézier control point is the key plus or minus (x, y)/3 (AnimX's
//    evaluateCurve), and a fixed tangent of angle a and weight w is (x, y) = 3w(cos a, sin a)
//    (Maya's devkit anim engine), so the handle is w(cos a, sin a) seconds and internal units;
//  - an unweighted curve ignores the weights: its handles are a third of the interval (AnimX
//    evaluates it as a Hermite segment from the tangents' slopes y/x).
#include "maya_anim.hpp"

#include <animcurve/io/maya_anim.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include <nlohmann/json.hpp>

#include <animcurve/engine/number.hpp>

#include "error_sink.hpp"

namespace animcurve {

namespace {

// The time units of the 1.1 specification with their frame rates (frames per second).
struct TimeUnit {
  std::string_view name;
  double fps;
};
constexpr TimeUnit kTimeUnits[] = {{"game", 15},  {"film", 24},         {"pal", 25},
                                   {"ntsc", 30},  {"show", 48},         {"palf", 50},
                                   {"ntscf", 60}, {"hour", 1.0 / 3600}, {"min", 1.0 / 60},
                                   {"sec", 1},    {"millisec", 1000}};
constexpr std::string_view kTimeUnitNames[] = {"game",  "film", "pal", "ntsc", "show",    "palf",
                                               "ntscf", "hour", "min", "sec",  "millisec"};

// A value unit and how many of it make one of Maya's internal units (cm, radian).
struct ValueUnit {
  std::string_view name;
  double per_internal;
};
constexpr ValueUnit kLinearUnits[] = {{"mm", 10},        {"cm", 1},           {"m", 0.01},
                                      {"km", 1e-5},      {"in", 1 / 2.54},    {"ft", 1 / 30.48},
                                      {"yd", 1 / 91.44}, {"mi", 1 / 160934.4}};
constexpr std::string_view kLinearUnitNames[] = {"mm", "cm", "m", "km", "in", "ft", "yd", "mi"};
constexpr ValueUnit kAngularUnits[] = {{"rad", 1},
                                       {"deg", 180 / std::numbers::pi},
                                       {"min", 180 * 60 / std::numbers::pi},
                                       {"sec", 180 * 3600 / std::numbers::pi}};
constexpr std::string_view kAngularUnitNames[] = {"rad", "deg", "min", "sec"};

constexpr std::string_view kInfinityNames[] = {"constant", "linear", "cycle", "cycleRelative",
                                               "oscillate"};
constexpr Extrapolation kInfinityModes[] = {Extrapolation::hold, Extrapolation::linear,
                                            Extrapolation::cycle, Extrapolation::cycle_offset,
                                            Extrapolation::oscillate};

enum class MayaTangent : std::uint8_t {
  global,
  fixed,
  linear,
  flat,
  spline,
  step,
  stepnext,
  slow,
  fast,
  clamped,
  plateau,
  automatic,
};
constexpr std::string_view kTangentNames[] = {"global", "fixed",   "linear",   "flat",
                                              "spline", "step",    "stepnext", "slow",
                                              "fast",   "clamped", "plateau",  "auto"};

std::string_view name_of(MayaTangent t) { return kTangentNames[static_cast<std::size_t>(t)]; }

std::string name_list(std::span<const std::string_view> names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    out += i == 0 ? "" : i + 1 == names.size() ? " or " : ", ";
    out += names[i];
  }
  return out;
}

// --- Reading ---------------------------------------------------------------------------------

struct Token {
  enum Kind : std::uint8_t { word, semicolon, open, close, end };
  Kind kind = end;
  std::string_view text;
  std::size_t line = 1, column = 1;
};

// Thrown inside the reader once its one error is in the sink; caught in load_maya_anim.
struct Refused {};

class Lexer {
 public:
  Lexer(std::string_view text, detail::ErrorSink& sink) : text_(text), sink_(sink) {}

  Token next() {
    skip();
    Token t;
    t.line = line_;
    t.column = column_;
    if (pos_ >= text_.size()) return t;
    const char c = text_[pos_];
    if (c == ';' || c == '{' || c == '}') {
      t.kind = c == ';' ? Token::semicolon : c == '{' ? Token::open : Token::close;
      t.text = text_.substr(pos_, 1);
      advance();
      return t;
    }
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !separator(text_[pos_])) {
      const auto u = static_cast<unsigned char>(text_[pos_]);
      if (u >= 0x80) {
        // Names and words become scene text, which is UTF-8.
        const std::size_t n = detail::utf8_sequence(text_, pos_);
        if (n == 0) fail("invalid UTF-8 (byte \\x" + hex(u) + "): a .anim file is text");
        for (std::size_t k = 0; k < n; ++k) advance();
        continue;
      }
      check_byte(text_[pos_]);
      advance();
    }
    t.kind = Token::word;
    t.text = text_.substr(start, pos_ - start);
    return t;
  }

 private:
  static bool separator(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f' || c == ';' ||
           c == '{' || c == '}';
  }

  void check_byte(char c) {
    const auto u = static_cast<unsigned char>(c);
    if (u == 0) fail("NUL byte: a .anim file is text");
    if (u < 0x20 && c != '\t') fail("control character \\x" + hex(u) + ": a .anim file is text");
  }

  static std::string hex(unsigned char u) {
    constexpr char kDigits[] = "0123456789ABCDEF";
    return {kDigits[u >> 4], kDigits[u & 0xF]};
  }

  [[noreturn]] void fail(const std::string& message) {
    sink_.at_line(ErrorKind::syntax, line_, column_, message);
    throw Refused{};
  }

  void advance() {
    const auto u = static_cast<unsigned char>(text_[pos_]);
    ++pos_;
    if (u == '\n') {
      ++line_;
      column_ = 1;
    } else if ((u & 0xC0) != 0x80) {
      ++column_;  // columns count code points: continuation bytes add none
    }
  }

  void skip() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f') {
        advance();
      } else if (c == '#' || (c == '/' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '/')) {
        while (pos_ < text_.size() && text_[pos_] != '\n') advance();
      } else {
        if (static_cast<unsigned char>(c) < 0x20) check_byte(c);
        return;
      }
    }
  }

  std::string_view text_;
  detail::ErrorSink& sink_;
  std::size_t pos_ = 0, line_ = 1, column_ = 1;
};

// The columns a token takes: its code points (UTF-8 continuation bytes add none).
std::size_t code_points(std::string_view text) {
  return static_cast<std::size_t>(std::count_if(text.begin(), text.end(), [](char c) {
    return (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  }));
}

// One statement: its words up to the ';' (or the '{' that opens a block).
struct Statement {
  std::vector<Token> words;
  Token terminator;  // the ';' or '{'
};

struct RawKey {
  Token time_token;
  double frame = 0, value = 0;
  MayaTangent in = MayaTangent::fixed, out = MayaTangent::fixed;
  Token in_token, out_token;
  double in_angle = 0, in_weight = 0, out_angle = 0, out_weight = 0;  // radians; weights
};

struct RawCurve {
  Token anim;  // the anim line's first word
  std::string name;
  std::string attribute;
  bool weighted = false;
  std::string output = "unitless";
  double value_per_internal = 1.0;  // file value units per internal unit
  std::string unit;                 // for extras.units ("" for unitless)
  double fps = 24.0;
  Extrapolation pre = Extrapolation::hold, post = Extrapolation::hold;
  std::vector<RawKey> keys;
};

class Reader {
 public:
  Reader(std::string_view text, detail::ErrorSink& sink, const LoadLimits& limits)
      : lexer_(text, sink), sink_(sink), limits_(limits) {}

  Scene read(std::string_view file, std::vector<std::string>& notes) {
    header();
    if (curves_.empty()) {
      Token at;
      at.line = last_line_;
      error(ErrorKind::missing, at,
            "the file animates nothing: no anim line is followed by an animData block");
    }
    Scene scene;
    scene.version = 2;
    scene.name = std::filesystem::path(std::string(file)).stem().string();
    scene.fps = fps_;
    double last = 0;
    for (const RawCurve& c : curves_) last = std::max(last, c.keys.back().frame / c.fps);
    scene.duration = end_time_ && *end_time_ / fps_ > 0 ? *end_time_ / fps_ : last > 0 ? last : 1;
    if (!std::isfinite(scene.duration)) {
      error(ErrorKind::range, end_token_, "endTime is beyond the numeric domain");
    }
    nlohmann::json units = nlohmann::json::object();
    for (RawCurve& c : curves_) {
      ChannelSpec spec = to_spec(c, scene, notes);
      if (!c.unit.empty()) units[c.attribute] = c.unit;
      scene.channels.push_back(std::move(spec));
    }
    if (!units.empty()) {
      scene.extras = nlohmann::json{{"units", units}}.dump(
          -1, ' ', false, nlohmann::json::error_handler_t::replace);
    }
    return scene;
  }

 private:
  [[noreturn]] void error(ErrorKind kind, const Token& at, const std::string& message) {
    sink_.at_line(kind, at.line, at.column, message);
    throw Refused{};
  }

  static std::string quoted(std::string_view text) { return "'" + detail::printable(text) + "'"; }

  Token next() {
    if (peeked_) {
      Token t = *peeked_;
      peeked_.reset();
      return t;
    }
    return lexer_.next();
  }
  const Token& peek() {
    if (!peeked_) peeked_ = lexer_.next();
    return *peeked_;
  }

  // The words of a statement up to its ';' (or '{' when `block` allows one): every statement
  // stands on one line, so words on a later line mean its ';' is missing.
  Statement statement(const Token& first, bool block) {
    Statement s;
    s.words.push_back(first);
    for (;;) {
      Token t = next();
      if (t.kind == Token::word || t.kind == Token::semicolon || t.kind == Token::open ||
          t.kind == Token::close) {
        if (t.line != s.words.back().line) {
          const Token& last = s.words.back();
          Token at = last;
          at.column = last.column + code_points(last.text);
          error(ErrorKind::syntax, at,
                "missing ';' at the end of the line (every line outside braces ends with ';')");
        }
      }
      if (t.kind == Token::word) {
        s.words.push_back(t);
        continue;
      }
      if (t.kind == Token::semicolon || (block && t.kind == Token::open)) {
        s.terminator = t;
        return s;
      }
      if (t.kind == Token::end) {
        error(ErrorKind::syntax, t,
              "the file ends inside " + quoted(first.text) + ": ';' expected");
      }
      error(ErrorKind::syntax, t,
            "unexpected " + quoted(t.text) + " in " + quoted(first.text) + ": ';' expected");
    }
  }

  double number(const Token& t, std::string_view what) {
    double x = 0;
    const char* begin = t.text.data();
    const char* end = begin + t.text.size();
    const auto [ptr, ec] = std::from_chars(begin, end, x);
    if (ec == std::errc::result_out_of_range) {
      error(ErrorKind::range, t,
            std::string(what) + " " + quoted(t.text) + " is beyond the range of a double");
    }
    if (ec != std::errc() || ptr != end) {
      error(ErrorKind::type, t, std::string(what) + " " + quoted(t.text) + " is not a number");
    }
    if (!std::isfinite(x)) {
      error(ErrorKind::range, t, std::string(what) + " " + quoted(t.text) + " is not finite");
    }
    return x;
  }

  bool flag(const Token& t, std::string_view what) {
    if (t.text == "0") return false;
    if (t.text == "1") return true;
    error(ErrorKind::range, t, std::string(what) + " must be 0 or 1, not " + quoted(t.text));
  }

  void one_value(const Statement& s) {
    if (s.words.size() != 2) {
      const Token& at = s.words.size() < 2 ? s.terminator : s.words[2];
      error(s.words.size() < 2 ? ErrorKind::missing : ErrorKind::syntax, at,
            quoted(s.words[0].text) + " takes one value, it has " +
                std::to_string(s.words.size() - 1));
    }
  }

  [[noreturn]] void unknown(const Token& t, std::string_view what,
                            std::span<const std::string_view> names) {
    std::string message =
        std::string(what) + " " + quoted(t.text) + " is not one of " + name_list(names);
    const std::string_view close = closest_name(t.text, names);
    if (!close.empty()) message += "; did you mean '" + std::string(close) + "'?";
    error(ErrorKind::unknown_name, t, message);
  }

  double time_unit(const Token& t) {
    for (const TimeUnit& u : kTimeUnits) {
      if (t.text == u.name) return u.fps;
    }
    // The NNfps forms newer Maya versions write ("23.976fps", "120fps").
    if (t.text.size() > 3 && t.text.substr(t.text.size() - 3) == "fps") {
      double fps = 0;
      const char* begin = t.text.data();
      const char* end = begin + t.text.size() - 3;
      const auto [ptr, ec] = std::from_chars(begin, end, fps);
      if (ec == std::errc() && ptr == end && std::isfinite(fps) && fps > 0 && fps <= 1e6) {
        return fps;
      }
      error(ErrorKind::range, t,
            "time unit " + quoted(t.text) + ": NNfps needs a frame rate above 0 and at most 1e6");
    }
    unknown(t, "time unit", kTimeUnitNames);
  }

  const ValueUnit& value_unit(const Token& t, std::span<const ValueUnit> units,
                              std::span<const std::string_view> names, std::string_view what) {
    for (const ValueUnit& u : units) {
      if (t.text == u.name) return u;
    }
    unknown(t, what, names);
  }

  void header() {
    Token first = next();
    if (first.kind == Token::end) {
      error(ErrorKind::missing, first,
            "an empty file: a .anim file begins with 'animVersion 1.1;'");
    }
    if (first.kind != Token::word || first.text != "animVersion") {
      error(ErrorKind::missing, first,
            "a .anim file begins with 'animVersion 1.1;', not " + quoted(first.text));
    }
    Statement version = statement(first, false);
    one_value(version);
    const std::string_view v = version.words[1].text;
    if (v != "1.1" && v != "1.0") {
      error(ErrorKind::unsupported, version.words[1],
            "animVersion " + quoted(v) + ": this reader reads versions 1.1 and 1.0");
    }
    breakdown_ = v == "1.1";
    bool curves_started = false;
    for (;;) {
      Token t = next();
      if (t.kind == Token::end) {
        last_line_ = t.line;
        break;
      }
      if (t.kind != Token::word) {
        error(ErrorKind::syntax, t, "unexpected " + quoted(t.text) + " outside an animData block");
      }
      if (t.text == "anim") {
        curves_started = true;
        anim(t);
        continue;
      }
      static constexpr std::string_view kHeader[] = {"mayaVersion",   "timeUnit",    "linearUnit",
                                                     "angularUnit",   "startTime",   "endTime",
                                                     "startUnitless", "endUnitless", "animVersion"};
      if (std::find(std::begin(kHeader), std::end(kHeader), t.text) == std::end(kHeader)) {
        static constexpr std::string_view kAll[] = {"mayaVersion",   "timeUnit",    "linearUnit",
                                                    "angularUnit",   "startTime",   "endTime",
                                                    "startUnitless", "endUnitless", "anim"};
        unknown(t, "keyword", kAll);
      }
      if (curves_started || t.text == "animVersion") {
        error(ErrorKind::conflict, t,
              quoted(t.text) + " belongs to the header, before the first anim line" +
                  (t.text == "animVersion" ? " and only once" : ""));
      }
      Statement s = statement(t, false);
      if (t.text == "mayaVersion") {
        if (s.words.size() < 2)
          error(ErrorKind::missing, s.terminator, "mayaVersion needs a value");
      } else if (t.text == "timeUnit") {
        one_value(s);
        fps_ = time_unit(s.words[1]);
      } else if (t.text == "linearUnit") {
        one_value(s);
        linear_ = &value_unit(s.words[1], kLinearUnits, kLinearUnitNames, "linear unit");
      } else if (t.text == "angularUnit") {
        one_value(s);
        angular_ = &value_unit(s.words[1], kAngularUnits, kAngularUnitNames, "angular unit");
      } else {
        one_value(s);
        const double x = number(s.words[1], t.text);
        if (t.text == "endTime") {
          end_time_ = x;
          end_token_ = s.words[1];
        }
      }
    }
  }

  void anim(const Token& first) {
    Statement s = statement(first, false);
    // anim [fullAttribute leafAttribute node] row child attribute: the last three are indices.
    const std::size_t n = s.words.size() - 1;
    if (n < 3) {
      error(ErrorKind::missing, s.terminator,
            "an anim line is 'anim ATTRIBUTE LEAF NODE ROW CHILD INDEX;': it needs at least its "
            "three indices");
    }
    for (std::size_t i = n - 2; i <= n; ++i) {
      const Token& w = s.words[i];
      if (w.text.empty() ||
          !std::all_of(w.text.begin(), w.text.end(), [](char c) { return c >= '0' && c <= '9'; })) {
        error(ErrorKind::type, w,
              "anim line: " + quoted(w.text) + " should be an index (a whole number ≥ 0)");
      }
    }
    const std::size_t names = n - 3;
    const Token& after = peek();
    const bool has_data = after.kind == Token::word && after.text == "animData";
    if (!has_data) return;  // a node or attribute without animation
    if (names < 2) {
      error(ErrorKind::missing, s.words[0],
            "an anim line followed by animData names the attribute and its node: 'anim "
            "ATTRIBUTE LEAF NODE ROW CHILD INDEX;'");
    }
    if (curves_.size() >= limits_.max_channels) {
      error(ErrorKind::limit, first,
            "more than " + std::to_string(limits_.max_channels) + " anim curves");
    }
    RawCurve c;
    c.anim = first;
    c.attribute = std::string(s.words[names - 1].text);
    c.name = std::string(s.words[names].text) + "." + c.attribute;
    if (const auto [it, inserted] = lines_.try_emplace(c.name, first.line); !inserted) {
      error(ErrorKind::duplicate, s.words[names - 1],
            "the curve " + quoted(c.name) + " is given twice (first at line " +
                std::to_string(it->second) + ")");
    }
    c.fps = fps_;
    anim_data(next(), c);
    curves_.push_back(std::move(c));
  }

  void expect_open(const Token& keyword) {
    Token t = next();
    if (t.kind != Token::open) {
      error(ErrorKind::syntax, t,
            quoted(keyword.text) + " is followed by '{', not " +
                (t.kind == Token::end ? std::string("the end of the file") : quoted(t.text)));
    }
  }

  void anim_data(const Token& keyword, RawCurve& c) {
    expect_open(keyword);
    const ValueUnit* output_unit = nullptr;
    Token output_token;
    bool have_keys = false;
    for (;;) {
      Token t = next();
      if (t.kind == Token::close) break;
      if (t.kind == Token::end) {
        error(ErrorKind::syntax, t,
              "the file ends inside the animData block of " + quoted(c.name) + " (line " +
                  std::to_string(keyword.line) + "): '}' expected");
      }
      if (t.kind != Token::word) {
        error(ErrorKind::syntax, t, "unexpected " + quoted(t.text) + " in animData");
      }
      if (t.text == "keys") {
        if (have_keys) error(ErrorKind::duplicate, t, "a second keys block in one animData");
        have_keys = true;
        keys(t, c);
        continue;
      }
      Statement s = statement(t, false);
      const std::string_view k = t.text;
      if (k == "input") {
        one_value(s);
        if (s.words[1].text == "unitless") {
          error(ErrorKind::unsupported, s.words[1],
                "input unitless (a driven key's curve) has no time axis: animcurve reads curves "
                "of time");
        }
        if (s.words[1].text != "time") {
          static constexpr std::string_view kInputs[] = {"time", "unitless"};
          unknown(s.words[1], "input", kInputs);
        }
      } else if (k == "output") {
        one_value(s);
        static constexpr std::string_view kOutputs[] = {"linear", "angular", "unitless", "time"};
        const std::string_view o = s.words[1].text;
        if (o == "time") {
          error(ErrorKind::unsupported, s.words[1],
                "output time (a time-warp curve) is not read: animcurve reads linear, angular "
                "and unitless curves");
        }
        if (o != "linear" && o != "angular" && o != "unitless")
          unknown(s.words[1], "output", kOutputs);
        c.output = std::string(o);
      } else if (k == "weighted") {
        one_value(s);
        c.weighted = flag(s.words[1], "weighted");
      } else if (k == "preInfinity" || k == "postInfinity") {
        one_value(s);
        const auto* it =
            std::find(std::begin(kInfinityNames), std::end(kInfinityNames), s.words[1].text);
        if (it == std::end(kInfinityNames)) unknown(s.words[1], "infinity", kInfinityNames);
        const Extrapolation e = kInfinityModes[it - std::begin(kInfinityNames)];
        (k == "preInfinity" ? c.pre : c.post) = e;
      } else if (k == "inputUnit") {
        one_value(s);
        c.fps = time_unit(s.words[1]);
      } else if (k == "outputUnit") {
        one_value(s);
        output_token = s.words[1];
        output_unit = &output_unit_of(s.words[1]);
      } else if (k == "tangentType") {
        one_value(s);
        (void)tangent_type(s.words[1]);
      } else {
        static constexpr std::string_view kData[] = {"input",       "output",       "weighted",
                                                     "preInfinity", "postInfinity", "inputUnit",
                                                     "outputUnit",  "tangentType",  "keys"};
        unknown(t, "animData keyword", kData);
      }
    }
    if (!have_keys || c.keys.empty()) {
      error(ErrorKind::missing, keyword, "the animData of " + quoted(c.name) + " has no keys");
    }
    if (c.output == "linear") {
      const ValueUnit& u = output_unit != nullptr ? *output_unit : *linear_;
      if (output_unit != nullptr && !is_linear(*output_unit)) {
        error(ErrorKind::mismatch, output_token,
              "outputUnit " + quoted(output_unit->name) + " is no linear unit for output linear");
      }
      c.value_per_internal = u.per_internal;
      c.unit = std::string(u.name);
    } else if (c.output == "angular") {
      const ValueUnit& u = output_unit != nullptr ? *output_unit : *angular_;
      if (output_unit != nullptr && is_linear(*output_unit)) {
        error(ErrorKind::mismatch, output_token,
              "outputUnit " + quoted(output_unit->name) + " is no angular unit for output angular");
      }
      c.value_per_internal = u.per_internal;
      c.unit = u.name == "deg"   ? "degrees"
               : u.name == "rad" ? "radians"
               : u.name == "min" ? "arcminutes"
                                 : "arcseconds";
    }
  }

  static bool is_linear(const ValueUnit& u) {
    return &u >= std::begin(kLinearUnits) && &u < std::end(kLinearUnits);
  }

  const ValueUnit& output_unit_of(const Token& t) {
    for (const ValueUnit& u : kLinearUnits)
      if (t.text == u.name) return u;
    for (const ValueUnit& u : kAngularUnits)
      if (t.text == u.name) return u;
    static constexpr std::string_view kUnits[] = {"mm", "cm", "m",   "km",  "in",  "ft",
                                                  "yd", "mi", "rad", "deg", "min", "sec"};
    unknown(t, "output unit", kUnits);
  }

  MayaTangent tangent_type(const Token& t) {
    for (std::size_t i = 0; i < std::size(kTangentNames); ++i) {
      if (t.text == kTangentNames[i]) return static_cast<MayaTangent>(i);
    }
    unknown(t, "tangent type", kTangentNames);
  }

  double angle(const Token& t) {
    const double a = number(t, "tangent angle") / angular_->per_internal;
    if (!(std::abs(a) < std::numbers::pi / 2)) {
      error(ErrorKind::range, t,
            "tangent angle " + quoted(t.text) + " must be strictly between -90 and 90 degrees");
    }
    return a;
  }

  double weight(const Token& t) {
    const double w = number(t, "tangent weight");
    if (w < 0) error(ErrorKind::range, t, "tangent weight " + quoted(t.text) + " is negative");
    return w;
  }

  void keys(const Token& keyword, RawCurve& c) {
    expect_open(keyword);
    for (;;) {
      Token t = next();
      if (t.kind == Token::close) return;
      if (t.kind == Token::end) {
        error(ErrorKind::syntax, t,
              "the file ends inside the keys of " + quoted(c.name) + " (line " +
                  std::to_string(keyword.line) + "): '}' expected");
      }
      if (t.kind != Token::word) {
        error(ErrorKind::syntax, t, "unexpected " + quoted(t.text) + " in a keys block");
      }
      Statement s = statement(t, false);
      if (c.keys.size() >= limits_.max_points) {
        error(ErrorKind::limit, t,
              "more than " + std::to_string(limits_.max_points) + " keys in one curve");
      }
      c.keys.push_back(key(s, c));
    }
  }

  RawKey key(const Statement& s, const RawCurve& c) {
    const std::vector<Token>& w = s.words;
    const std::size_t fixed_fields = breakdown_ ? 7 : 6;
    const char* layout = breakdown_
                             ? "time value inTangent outTangent tanLocked weightLocked breakdown"
                             : "time value inTangent outTangent tanLocked weightLocked";
    if (w.size() < 4) {
      error(ErrorKind::missing, s.terminator,
            "a key line has " + std::to_string(fixed_fields) + " fields (" + layout +
                ") and an angle and a weight per fixed tangent; this one has " +
                std::to_string(w.size()));
    }
    RawKey k;
    k.time_token = w[0];
    k.frame = number(w[0], "key time");
    k.value = number(w[1], "key value");
    k.in = tangent_type(w[2]);
    k.out = tangent_type(w[3]);
    k.in_token = w[2];
    k.out_token = w[3];
    for (const Token* g : {&w[2], &w[3]}) {
      if (g->text == "global") {
        error(ErrorKind::unsupported, *g,
              "tangent type 'global' (the tangent of Maya's current preferences) has no fixed "
              "meaning in a file: give the tangent type itself");
      }
    }
    const std::size_t expected =
        fixed_fields + (k.in == MayaTangent::fixed ? 2 : 0) + (k.out == MayaTangent::fixed ? 2 : 0);
    if (w.size() < expected) {
      error(ErrorKind::missing, s.terminator,
            "a key line with these tangents has " + std::to_string(expected) + " fields (" +
                layout + (k.in == MayaTangent::fixed ? ", inAngle inWeight" : "") +
                (k.out == MayaTangent::fixed ? ", outAngle outWeight" : "") + "); this one has " +
                std::to_string(w.size()));
    }
    if (w.size() > expected) {
      error(ErrorKind::syntax, w[expected],
            "a key line with these tangents has " + std::to_string(expected) + " fields; " +
                quoted(w[expected].text) + " is one too many");
    }
    (void)flag(w[4], "tanLocked");
    (void)flag(w[5], "weightLocked");
    if (breakdown_) (void)flag(w[6], "breakdown");
    std::size_t i = fixed_fields;
    if (k.in == MayaTangent::fixed) {
      k.in_angle = angle(w[i]);
      k.in_weight = weight(w[i + 1]);
      i += 2;
    }
    if (k.out == MayaTangent::fixed) {
      k.out_angle = angle(w[i]);
      k.out_weight = weight(w[i + 1]);
    }
    if (!c.keys.empty() && !(k.frame > c.keys.back().frame)) {
      error(ErrorKind::order, w[0],
            "key times must increase: " + quoted(w[0].text) + " does not come after " +
                quoted(c.keys.back().time_token.text) + " (line " +
                std::to_string(c.keys.back().time_token.line) + ")");
    }
    return k;
  }

  // The key-form side of a Maya tangent; `approximated` counts the types it only approximates.
  Tangent side(MayaTangent type, double angle, double weight, const RawCurve& c,
               std::map<std::string, std::pair<std::size_t, Token>>& approximated,
               const Token& at) const {
    Tangent t;
    const auto approx = [&](TangentRule rule) {
      auto [it, inserted] = approximated.try_emplace(std::string(name_of(type)), 0, at);
      ++it->second.first;
      t.rule = rule;
    };
    switch (type) {
      case MayaTangent::fixed:
        t.rule = TangentRule::given;
        t.slope = std::tan(angle) * c.value_per_internal;
        if (c.weighted) t.width = weight * std::cos(angle);
        break;
      case MayaTangent::linear: t.rule = TangentRule::linear; break;
      case MayaTangent::spline: t.rule = TangentRule::spline; break;
      case MayaTangent::automatic: t.rule = TangentRule::auto_ease; break;
      case MayaTangent::flat:
      case MayaTangent::step:
      case MayaTangent::stepnext:
      case MayaTangent::global: t.rule = TangentRule::flat; break;
      case MayaTangent::clamped:
      case MayaTangent::slow:
      case MayaTangent::fast: approx(TangentRule::spline); break;
      case MayaTangent::plateau: approx(TangentRule::auto_ease); break;
    }
    return t;
  }

  ChannelSpec to_spec(const RawCurve& c, const Scene& scene, std::vector<std::string>& notes) {
    ChannelSpec spec;
    spec.name = c.name;
    spec.pre = c.pre;
    spec.post = c.post;
    spec.wrap = false;
    std::map<std::string, std::pair<std::size_t, Token>> approximated;
    for (std::size_t i = 0; i < c.keys.size(); ++i) {
      const RawKey& r = c.keys[i];
      Key k;
      k.t = r.frame / c.fps;
      k.v = r.value;
      if (!std::isfinite(k.t))
        error(ErrorKind::range, r.time_token, "the key time in seconds is not finite");
      const bool last = i + 1 == c.keys.size();
      if (r.out == MayaTangent::step) {
        k.interp = Interp::held;
      } else if (r.out == MayaTangent::stepnext) {
        k.interp = last ? Interp::held : Interp::held_next;
      } else if (!last && r.out == MayaTangent::linear && c.keys[i + 1].in == MayaTangent::linear) {
        k.interp = Interp::linear;
      } else {
        k.interp = Interp::bezier;
      }
      k.in = side(r.in, r.in_angle, r.in_weight, c, approximated, r.in_token);
      k.out = side(r.out, r.out_angle, r.out_weight, c, approximated, r.out_token);
      spec.keys.push_back(k);
    }
    apply_scene_timing(scene, spec);
    // Whatever Channel::build refuses (a number beyond the numeric domain) is located at the
    // key it is about.
    const ChannelBuild built = Channel::build(spec);
    if (!built.ok()) {
      const SpecError& e = built.errors.front();
      Token at = c.anim;
      if (e.where.rfind("/keys/", 0) == 0) {
        std::size_t index = 0;
        const std::string_view rest = std::string_view(e.where).substr(6);
        std::from_chars(rest.data(), rest.data() + rest.size(), index);
        if (index < c.keys.size()) at = c.keys[index].time_token;
      }
      error(e.kind, at, c.name + ": " + e.message);
    }
    for (const auto& [type, count_at] : approximated) {
      const Token& at = count_at.second;
      const std::string rule = type == "plateau" ? "auto-ease" : "spline";
      notes.push_back(file_ + ":" + std::to_string(at.line) + ":" + std::to_string(at.column) +
                      ": " + c.name + ": " + std::to_string(count_at.first) + " '" + type +
                      "' tangent" + (count_at.first == 1 ? "" : "s") + " read as the rule '" +
                      rule + "' (approximated: AnimX computes only Maya's auto tangents)");
    }
    return spec;
  }

 public:
  std::string file_;

 private:
  Lexer lexer_;
  detail::ErrorSink& sink_;
  const LoadLimits& limits_;
  std::optional<Token> peeked_;
  bool breakdown_ = true;
  double fps_ = 24.0;  // Maya's default UI units: film, cm, deg
  const ValueUnit* linear_ = &kLinearUnits[1];
  const ValueUnit* angular_ = &kAngularUnits[1];
  std::optional<double> end_time_;
  std::size_t last_line_ = 1;
  Token end_token_;
  std::vector<RawCurve> curves_;
  std::map<std::string, std::size_t> lines_;  // each curve's anim line, by name
};

// --- Writing ---------------------------------------------------------------------------------

struct OutTangent {
  std::string_view type = "fixed";
  glm::dvec2 handle{0, 0};  // fixed: the handle vector (seconds, file value units), forward
};

struct OutKey {
  double t = 0, v = 0;
  OutTangent in, out;
};

// A word of a .anim line: no white space, ';' or braces, and no comment at its start.
bool writable_name(std::string_view name) {
  if (name.empty() || name[0] == '#' || name.rfind("//", 0) == 0) return false;
  for (char c : name) {
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f' || c == ';' ||
        c == '{' || c == '}' || static_cast<unsigned char>(c) < 0x20)
      return false;
  }
  return true;
}

// θ of the cubic Hermite on [a, b] with end values and slopes.
double hermite(double t, double a, double b, double va, double vb, double sa, double sb) {
  const double h = b - a;
  const double s = (t - a) / h;
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * va + (s3 - 2 * s2 + s) * h * sa + (-2 * s3 + 3 * s2) * vb +
         (s3 - s2) * h * sb;
}

// An easing or slerp segment as Hermite pieces within `tolerance`: the inner keys and the
// slopes at the segment's ends; the measured deviation.
struct Baked {
  std::vector<OutKey> inner;
  OutTangent first_out, last_in;
  double deviation = 0;
  // Where a piece stayed beyond the tolerance at the smallest width: a jump of the easing
  // itself (expo's at its start), which no cubic piece holds.
  std::vector<double> jumps;
};

// One point of a baked segment: its time, value and slope.
struct Sample {
  double t, v, s;
};

// The slope a Hermite piece uses at a sample: the segment's own, limited to three times the
// piece's chord as Fritsch and Carlson limit a monotone Hermite's (an easing's vertical end,
// or one beside a bounce's kink, would overshoot), so the pieces converge as they shrink.
double limited(double slope, double chord) {
  const double limit = 3 * std::abs(chord);
  return std::clamp(std::isfinite(slope) ? slope : std::copysign(limit, chord), -limit, limit);
}

// Splits [a, b] in halves until its Hermite piece is within `tolerance` (bounded depth: a
// kink, as bounce has, is approached but never met exactly), appending the pieces' ends.
void bake_piece(const Segment& seg, Sample a, Sample b, double tolerance, int depth,
                std::vector<std::pair<Sample, Sample>>& pieces, Baked& out) {
  constexpr int kSamples = 16;
  constexpr int kMaxDepth = 40;
  const double chord = (b.v - a.v) / (b.t - a.t);
  const double sa = limited(a.s, chord), sb = limited(b.s, chord);
  double worst = 0;
  for (int k = 1; k < kSamples; ++k) {
    const double t = a.t + (b.t - a.t) * k / kSamples;
    worst = std::max(
        worst, std::abs(hermite(t, a.t, b.t, a.v, b.v, sa, sb) - evaluate_segment(seg, t).value));
  }
  const double mid = 0.5 * (a.t + b.t);
  if (worst > tolerance && depth < kMaxDepth && mid > a.t && mid < b.t) {
    const Evaluation e = evaluate_segment(seg, mid);
    const Sample m{mid, e.value, e.slope};
    bake_piece(seg, a, m, tolerance, depth + 1, pieces, out);
    bake_piece(seg, m, b, tolerance, depth + 1, pieces, out);
    return;
  }
  out.deviation = std::max(out.deviation, worst);
  if (worst > tolerance && (out.jumps.empty() || out.jumps.back() != a.t)) out.jumps.push_back(a.t);
  pieces.push_back({Sample{a.t, a.v, sa}, Sample{b.t, b.v, sb}});
}

Baked bake(const Segment& seg, double tolerance) {
  Baked out;
  const Evaluation e0 = evaluate_segment(seg, seg.t0()), e1 = evaluate_segment(seg, seg.t1());
  std::vector<std::pair<Sample, Sample>> pieces;
  bake_piece(seg, Sample{seg.t0(), seg.bezier.v[0].y, e0.slope},
             Sample{seg.t1(), seg.bezier.v[3].y, e1.slope}, tolerance, 0, pieces, out);
  const auto handle = [](const Sample& a, const Sample& b, double slope) {
    const double width = (b.t - a.t) / 3;
    return glm::dvec2(width, slope * width);
  };
  out.first_out.handle =
      handle(pieces.front().first, pieces.front().second, pieces.front().first.s);
  out.last_in.handle = handle(pieces.back().first, pieces.back().second, pieces.back().second.s);
  for (std::size_t i = 1; i < pieces.size(); ++i) {
    // The key between two pieces: each side keeps its piece's limited slope.
    const auto& [a, b] = pieces[i - 1];
    const auto& [c, d] = pieces[i];
    OutKey k;
    k.t = c.t;
    k.v = c.v;
    k.in.handle = handle(a, b, b.s);
    k.out.handle = handle(c, d, c.s);
    out.inner.push_back(k);
  }
  return out;
}

std::string time_unit_name(double fps) {
  for (const TimeUnit& u : kTimeUnits) {
    if (u.fps == fps && u.fps >= 15) return std::string(u.name);
  }
  return format_number(fps) + "fps";
}

}  // namespace

namespace detail {

SceneLoad load_maya_anim(std::string_view text, std::string_view file, const LoadLimits& limits) {
  SceneLoad out;
  ErrorSink sink(out.errors, file, limits.max_errors);
  try {
    Reader reader(text, sink, limits);
    reader.file_ = std::string(file);
    Scene scene = reader.read(file, out.notes);
    out.scene = std::move(scene);
  } catch (const Refused&) {
    out.scene.reset();
    out.notes.clear();
  }
  return out;
}

}  // namespace detail

MayaAnimExport export_maya_anim(const Scene& scene, std::span<const Channel> channels,
                                const MayaAnimExportOptions& options) {
  MayaAnimExport out;
  const auto fail = [&](std::string message) {
    out.errors.push_back({ErrorKind::unsupported, "", 0, 0, "", std::move(message)});
    return out;
  };
  if (channels.size() != scene.channels.size()) {
    return fail("the channels are not the scene's: build them with build_channels");
  }
  if (!(std::isfinite(options.tolerance) && options.tolerance > 0)) {
    out.errors.push_back(
        {ErrorKind::range, "", 0, 0, "", "the tolerance must be a positive number"});
    return out;
  }
  if (!(std::isfinite(scene.fps) && scene.fps > 0)) {
    out.errors.push_back({ErrorKind::range, "", 0, 0, "/fps", "the frame rate must be above 0"});
    return out;
  }
  std::vector<bool> in_quat(channels.size(), false);
  for (const Track& track : scene.tracks) {
    if (track.type != ValueType::quat) continue;
    for (std::size_t i = 0; i < component_count(track.type); ++i) in_quat[track.first + i] = true;
    out.skipped.push_back(track.name + " (a quaternion track: .anim holds scalar curves)");
  }
  const bool radians = [&] {
    for (const Channel& c : channels)
      if (channel_unit(scene, c.name()) == "radians") return true;
    return false;
  }();
  const ValueUnit& angular = radians ? kAngularUnits[0] : kAngularUnits[1];
  const double fps = scene.fps;

  std::string body;
  for (std::size_t index = 0; index < channels.size(); ++index) {
    if (in_quat[index]) continue;
    const Channel& c = channels[index];
    const std::string& name = c.name();
    const std::size_t dot = name.find('.');
    std::string node = dot == std::string::npos ? name : name.substr(0, dot);
    std::string attribute = dot == std::string::npos ? "value" : name.substr(dot + 1);
    if (node.empty() || attribute.empty() || !writable_name(node) || !writable_name(attribute)) {
      out.skipped.push_back(
          name +
          " (a .anim word holds no white space, ';', '{' or '}' and starts with no '#' or '//')");
      continue;
    }
    MayaAnimChannelReport report;
    report.name = name;
    report.curve = node + "." + attribute;
    report.output = attribute.rfind("rotate", 0) == 0      ? "angular"
                    : attribute.rfind("translate", 0) == 0 ? "linear"
                                                           : "unitless";
    const double per_internal = report.output == "angular" ? angular.per_internal : 1.0;
    if (!c.key_form() && (c.curve() == CurveType::b_spline || c.curve() == CurveType::catmull_rom ||
                          c.curve() == CurveType::c2_interpolating)) {
      report.converted = std::string(to_string(c.curve()));
    }

    // The value range for the baking tolerance.
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Knot& k : c.knots()) {
      lo = std::min({lo, k.value, k.value_in});
      hi = std::max({hi, k.value, k.value_in});
    }
    report.range = hi > lo ? hi - lo : 0;
    const double tolerance = options.tolerance * (1 + report.range);

    std::vector<OutKey> keys;
    const std::span<const Knot> knots = c.knots();
    const std::span<const Segment> segments = c.segments();
    for (std::size_t i = 0; i < knots.size(); ++i) {
      OutKey k;
      k.t = knots[i].t;
      k.v = knots[i].value;
      // A held segment arrives with its own value, which is no dual value.
      if (i > 0 && knots[i].value_in != knots[i].value &&
          segments[i - 1].kind != SegmentKind::constant) {
        report.dual_values.push_back(k.t);
      }
      keys.push_back(k);
    }
    if (!report.dual_values.empty()) report.exact = false;
    // Tangents from the segments; easing and slerp segments add baked keys.
    std::vector<OutKey> written;
    for (std::size_t i = 0; i < keys.size(); ++i) {
      if (i == 0) written.push_back(keys[0]);
      if (i + 1 == keys.size()) break;
      const Segment& seg = segments[i];
      OutKey& start = written.back();
      OutKey next = keys[i + 1];
      const glm::dvec2* v = seg.bezier.v.data();
      switch (seg.kind) {
        case SegmentKind::constant:
          start.out.type = "step";
          next.in.type = "step";
          break;
        case SegmentKind::constant_next:
          start.out.type = "stepnext";
          next.in.type = "stepnext";
          break;
        case SegmentKind::linear:
          start.out.type = "linear";
          next.in.type = "linear";
          break;
        case SegmentKind::hermite:
        case SegmentKind::bezier:
          start.out.handle = v[1] - v[0];
          next.in.handle = v[3] - v[2];
          break;
        case SegmentKind::easing:
        case SegmentKind::slerp: {
          Baked b = bake(seg, tolerance);
          start.out = b.first_out;
          next.in = b.last_in;
          report.exact = false;
          ++report.baked;
          report.deviation = std::max(report.deviation, b.deviation);
          report.jumps.insert(report.jumps.end(), b.jumps.begin(), b.jumps.end());
          for (OutKey& inner : b.inner) written.push_back(inner);
          break;
        }
      }
      written.push_back(next);
    }
    // The ends' outer tangents carry the slopes of linear extrapolation.
    const double first_width =
        segments.empty() ? 1 / (3 * fps) : (segments.front().t1() - segments.front().t0()) / 3;
    const double last_width =
        segments.empty() ? 1 / (3 * fps) : (segments.back().t1() - segments.back().t0()) / 3;
    written.front().in = OutTangent{"fixed", {first_width, c.pre_slope() * first_width}};
    written.back().out = OutTangent{"fixed", {last_width, c.post_slope() * last_width}};
    if (segments.empty()) written.back().in = written.front().in;

    const auto infinity = [&](Extrapolation e) {
      if (c.wraps()) return std::string_view("cycle");
      const auto* it = std::find(std::begin(kInfinityModes), std::end(kInfinityModes), e);
      return kInfinityNames[it - std::begin(kInfinityModes)];
    };
    const auto tangent_text = [&](const OutTangent& t, std::string& fields) {
      if (t.type != "fixed") return;
      const double dx = t.handle.x;
      double dy = t.handle.y / per_internal;
      double a = std::atan2(dy, dx);
      if (!(std::abs(a) < std::numbers::pi / 2)) {
        // A vertical handle: .anim angles stay inside ±90°; the nearest one is written.
        a = std::copysign(std::nextafter(std::numbers::pi / 2, 0.0), dy);
        report.exact = false;
      }
      const double w = std::hypot(dx, dy);
      fields += " " + format_number(a * angular.per_internal) + " " + format_number(w);
    };
    std::string lines;
    for (const OutKey& k : written) {
      std::string extra;
      tangent_text(k.in, extra);
      tangent_text(k.out, extra);
      lines += "    " + format_number(k.t * fps) + " " + format_number(k.v) + " " +
               std::string(k.in.type) + " " + std::string(k.out.type) + " 0 0 0" + extra + ";\n";
    }
    report.keys = written.size();
    body += "anim " + attribute + " " + attribute + " " + node + " 0 0 " + std::to_string(index) +
            ";\nanimData {\n  input time;\n  output " + report.output + ";\n  weighted 1;\n" +
            "  preInfinity " + std::string(infinity(c.pre())) + ";\n  postInfinity " +
            std::string(infinity(c.post())) + ";\n  keys {\n" + lines + "  }\n}\n";
    out.channels.push_back(std::move(report));
  }
  if (out.channels.empty()) {
    return fail("the scene has no scalar channel .anim can hold");
  }
  out.text = "animVersion 1.1;\nmayaVersion " +
             (options.maya_version.empty() ? std::string("animcurve") : options.maya_version) +
             ";\ntimeUnit " + time_unit_name(fps) + ";\nlinearUnit cm;\nangularUnit " +
             std::string(angular.name) + ";\nstartTime 0;\nendTime " +
             format_number(scene.duration * fps) + ";\n" + body;
  return out;
}

}  // namespace animcurve
