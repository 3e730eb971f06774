// glTF 2.0 animations → scenes of tracks. The container (glb header and chunks), the JSON depth
// and the buffers' URIs are checked here before tinygltf parses the file, so tinygltf only
// ever reads what is safe to read; the accessors an animation uses are then read and
// validated here (types, ranges, strides, sparse substitution, the spec's normalised-integer
// conversions) and turned into key-form component specs.
#include "gltf.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <new>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include <animcurve/channels/track.hpp>
#include <animcurve/engine/number.hpp>

#include "animation_tracks.hpp"
#include "error_sink.hpp"

namespace animcurve::detail {
namespace {

constexpr int kByte = 5120;
constexpr int kUnsignedByte = 5121;
constexpr int kShort = 5122;
constexpr int kUnsignedShort = 5123;
constexpr int kUnsignedInt = 5125;
constexpr int kFloat = 5126;

constexpr std::uint32_t kChunkJson = 0x4E4F534A;  // "JSON"
constexpr std::uint32_t kChunkBin = 0x004E4942;   // "BIN\0"

std::uint32_t read_u32(std::string_view bytes, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) {
    v = (v << 8) | static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(i)]);
  }
  return v;
}

std::string in_quotes(std::string_view s) { return "'" + std::string(s) + "'"; }

// A value read from the file, as its float when it is one (every FLOAT component is).
std::string number(double v) {
  const auto f = static_cast<float>(v);
  if (std::isfinite(v) && static_cast<double>(f) == v) return format_number(f);
  return format_number(v);
}

std::string component_type_name(int type) {
  switch (type) {
    case kByte: return "BYTE (5120)";
    case kUnsignedByte: return "UNSIGNED_BYTE (5121)";
    case kShort: return "SHORT (5122)";
    case kUnsignedShort: return "UNSIGNED_SHORT (5123)";
    case 5124: return "INT (5124)";
    case kUnsignedInt: return "UNSIGNED_INT (5125)";
    case kFloat: return "FLOAT (5126)";
    case 5130: return "DOUBLE (5130)";
    default: return std::to_string(type);
  }
}

std::size_t component_size(int type) {
  switch (type) {
    case kByte:
    case kUnsignedByte: return 1;
    case kShort:
    case kUnsignedShort: return 2;
    case 5124:
    case kUnsignedInt:
    case kFloat: return 4;
    case 5130: return 8;
    default: return 0;
  }
}

std::size_t type_components(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    case TINYGLTF_TYPE_MAT2: return 4;
    case TINYGLTF_TYPE_MAT3: return 9;
    case TINYGLTF_TYPE_MAT4: return 16;
    default: return 0;
  }
}

std::string type_name(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return "SCALAR";
    case TINYGLTF_TYPE_VEC2: return "VEC2";
    case TINYGLTF_TYPE_VEC3: return "VEC3";
    case TINYGLTF_TYPE_VEC4: return "VEC4";
    case TINYGLTF_TYPE_MAT2: return "MAT2";
    case TINYGLTF_TYPE_MAT3: return "MAT3";
    case TINYGLTF_TYPE_MAT4: return "MAT4";
    default: return std::to_string(type);
  }
}

// One component as the glTF 2.0 specification converts it to a float ("Animations": the
// normalised integer formulas).
double component_value(const unsigned char* p, int type) {
  switch (type) {
    case kByte: {
      std::int8_t c;
      std::memcpy(&c, p, 1);
      return std::max(c / 127.0, -1.0);
    }
    case kUnsignedByte: return p[0] / 255.0;
    case kShort: {
      std::int16_t c;
      std::memcpy(&c, p, 2);
      return std::max(c / 32767.0, -1.0);
    }
    case kUnsignedShort: {
      std::uint16_t c;
      std::memcpy(&c, p, 2);
      return c / 65535.0;
    }
    case kFloat: {
      float f;
      std::memcpy(&f, p, 4);
      return f;
    }
    default: return 0.0;
  }
}

// A sparse index (UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT).
std::size_t read_index(const unsigned char* p, int type) {
  if (type == kUnsignedByte) return p[0];
  if (type == kUnsignedShort) {
    std::uint16_t c;
    std::memcpy(&c, p, 2);
    return c;
  }
  std::uint32_t c;
  std::memcpy(&c, p, 4);
  return c;
}

// --- Before tinygltf: the container, the JSON's depth, the buffers' URIs ---

struct Container {
  std::string_view json;  // the JSON text (the whole file, or the glb's JSON chunk)
  bool binary = false;
  std::size_t bin_size = 0;  // the glb's BIN chunk, 0 when absent
  bool has_bin = false;
};

std::optional<Container> read_container(std::string_view bytes, ErrorSink& sink) {
  Container c;
  if (bytes.size() < 4 || bytes.substr(0, 4) != "glTF") {
    std::size_t i = bytes.starts_with("\xEF\xBB\xBF") ? 3 : 0;
    while (i < bytes.size() &&
           (bytes[i] == ' ' || bytes[i] == '\t' || bytes[i] == '\n' || bytes[i] == '\r')) {
      ++i;
    }
    if (i >= bytes.size() || bytes[i] != '{') {
      sink.at(ErrorKind::syntax, "", "not glTF: neither the glb magic \"glTF\" nor a JSON object");
      return std::nullopt;
    }
    c.json = bytes.substr(i);
    return c;
  }
  c.binary = true;
  if (bytes.size() < 12) {
    sink.at(ErrorKind::syntax, "",
            "truncated glb: " + std::to_string(bytes.size()) + " bytes, the header alone has 12");
    return std::nullopt;
  }
  const std::uint32_t version = read_u32(bytes, 4);
  const std::uint32_t length = read_u32(bytes, 8);
  // Version 1 glb files exist (KHR_binary_glTF); any other number after the magic means the
  // four letters were a coincidence, or the rest of the file is damaged.
  if (version == 1) {
    sink.at(ErrorKind::unsupported, "", "glb version 1: only version 2 is read");
    return std::nullopt;
  }
  if (version != 2) {
    sink.at(ErrorKind::syntax, "",
            "not a glTF file: it starts with the glb magic \"glTF\" but its header gives version " +
                std::to_string(version) + " (a glb is version 2)");
    return std::nullopt;
  }
  if (length > bytes.size()) {
    sink.at(ErrorKind::syntax, "",
            "truncated glb: the header gives a length of " + std::to_string(length) +
                " bytes, the file has " + std::to_string(bytes.size()));
    return std::nullopt;
  }
  if (length < bytes.size()) {
    sink.at(ErrorKind::syntax, "",
            "wrong glb length: the header gives " + std::to_string(length) +
                " bytes, the file has " + std::to_string(bytes.size()));
    return std::nullopt;
  }
  if (length < 20) {
    sink.at(ErrorKind::syntax, "", "truncated glb: no JSON chunk after the 12-byte header");
    return std::nullopt;
  }
  const std::uint32_t json_length = read_u32(bytes, 12);
  const std::uint32_t json_type = read_u32(bytes, 16);
  if (json_type != kChunkJson) {
    sink.at(
        ErrorKind::syntax, "",
        "wrong glb chunk: the first chunk must be JSON (0x4E4F534A), got 0x" + [&] {
          char b[16];
          std::snprintf(b, sizeof b, "%08X", json_type);
          return std::string(b);
        }());
    return std::nullopt;
  }
  if (json_length == 0 || json_length > length - 20) {
    sink.at(ErrorKind::syntax, "",
            "wrong glb chunk length: the JSON chunk claims " + std::to_string(json_length) +
                " bytes, " + std::to_string(length - 20) + " follow its header");
    return std::nullopt;
  }
  if (json_length % 4 != 0) {
    sink.at(ErrorKind::syntax, "",
            "wrong glb chunk length: the JSON chunk's " + std::to_string(json_length) +
                " bytes are not a multiple of 4 (chunks end on a 4-byte boundary)");
    return std::nullopt;
  }
  c.json = bytes.substr(20, json_length);
  const std::size_t at = 20 + static_cast<std::size_t>(json_length);
  if (at < length) {
    if (length - at < 8) {
      sink.at(ErrorKind::syntax, "",
              "truncated glb: " + std::to_string(length - at) +
                  " bytes after the JSON chunk, a chunk header has 8");
      return std::nullopt;
    }
    const std::uint32_t bin_length = read_u32(bytes, at);
    const std::uint32_t bin_type = read_u32(bytes, at + 4);
    if (bin_type != kChunkBin) {
      sink.at(ErrorKind::syntax, "",
              "wrong glb chunk: the chunk after the JSON chunk must be BIN (0x004E4942)");
      return std::nullopt;
    }
    if (bin_length > length - at - 8 || bin_length < 4 || bin_length % 4 != 0) {
      sink.at(ErrorKind::syntax, "",
              "wrong glb chunk length: the BIN chunk claims " + std::to_string(bin_length) +
                  " bytes, " + std::to_string(length - at - 8) +
                  " follow its header (a multiple of 4, at least 4)");
      return std::nullopt;
    }
    c.has_bin = true;
    c.bin_size = bin_length;
  }
  return c;
}

// The deepest nesting of arrays and objects in JSON text (strings skipped), so that no
// recursive parser meets a file deeper than the limit.
std::size_t json_depth(std::string_view text) {
  std::size_t depth = 0, deepest = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    if (in_string) {
      if (ch == '\\') {
        ++i;
      } else if (ch == '"') {
        in_string = false;
      }
    } else if (ch == '"') {
      in_string = true;
    } else if (ch == '{' || ch == '[') {
      deepest = std::max(deepest, ++depth);
    } else if ((ch == '}' || ch == ']') && depth > 0) {
      --depth;
    }
  }
  return deepest;
}

bool is_data_uri(std::string_view uri) { return uri.starts_with("data:"); }

constexpr std::string_view kBufferDataPrefixes[] = {"data:application/octet-stream;base64,",
                                                    "data:application/gltf-buffer;base64,"};

// The bytes a base64 text decodes to, or nullopt when it is not base64.
std::optional<std::size_t> base64_size(std::string_view text) {
  std::size_t n = text.size();
  std::size_t pad = 0;
  while (n > 0 && text[n - 1] == '=' && pad < 2) {
    --n;
    ++pad;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const char c = text[i];
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    c == '+' || c == '/';
    if (!ok) return std::nullopt;
  }
  if ((n + pad) % 4 != 0 && pad != 0) return std::nullopt;
  return n * 3 / 4;
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string percent_decoded(std::string_view uri) {
  std::string out;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size()) {
      const int hi = hex_digit(uri[i + 1]), lo = hex_digit(uri[i + 2]);
      if (hi >= 0 && lo >= 0) {
        out += static_cast<char>(hi * 16 + lo);
        i += 2;
        continue;
      }
    }
    out += uri[i];
  }
  return out;
}

// Why an external URI may not be read ("" when it may): the file must lie below the glTF
// file's own directory.
std::string refused_uri(std::string_view uri) {
  if (uri.empty()) return "an empty URI";
  if (uri.find('\0') != std::string_view::npos) return "a URI with a NUL byte";
  if (uri.front() == '/' || uri.front() == '\\') return "an absolute path";
  if (uri.find(':') != std::string_view::npos) {
    return "a URI with a scheme or a drive (only relative paths and data URIs are read)";
  }
  if (uri.find('\\') != std::string_view::npos) return "a path with a backslash";
  std::size_t start = 0;
  while (start <= uri.size()) {
    std::size_t end = uri.find('/', start);
    if (end == std::string_view::npos) end = uri.size();
    if (uri.substr(start, end - start) == "..") {
      return "a path that climbs out of the file's directory with \"..\"";
    }
    start = end + 1;
  }
  return "";
}

std::string normal_path(const std::string& path) {
  return std::filesystem::path(path).lexically_normal().generic_string();
}

std::string joined_path(const std::string& base_dir, const std::string& relative) {
  if (base_dir.empty()) return relative;
  return (std::filesystem::path(base_dir) / relative).generic_string();
}

// The external files tinygltf may read: normalised path → the buffer's byteLength (the bytes
// handed over; the rest of a longer file is not read).
struct FileAccess {
  std::map<std::string, std::size_t> allowed;
};

bool fs_file_exists(const std::string& path, void* user) {
  const auto* access = static_cast<const FileAccess*>(user);
  return access->allowed.count(normal_path(path)) > 0;
}

std::string fs_expand(const std::string& path, void*) { return path; }

bool fs_read(std::vector<unsigned char>* out, std::string* err, const std::string& path,
             void* user) {
  const auto* access = static_cast<const FileAccess*>(user);
  const auto found = access->allowed.find(normal_path(path));
  if (found == access->allowed.end()) {
    if (err) *err += "not read: " + path + "\n";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (err) *err += "cannot open " + path + "\n";
    return false;
  }
  out->assign(found->second, 0);
  in.read(reinterpret_cast<char*>(out->data()), static_cast<std::streamsize>(found->second));
  if (static_cast<std::size_t>(in.gcount()) != found->second) {
    if (err) *err += "cannot read " + path + "\n";
    return false;
  }
  return true;
}

bool fs_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "writing is not available\n";
  return false;
}

// Images are not needed for animations and never decoded.
bool ignore_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                  const unsigned char*, int, void*) {
  return true;
}

std::optional<std::size_t> json_index(const nlohmann::json& v) {
  if (v.is_number_unsigned()) return v.get<std::size_t>();
  if (v.is_number_integer() && v.get<std::int64_t>() >= 0) {
    return static_cast<std::size_t>(v.get<std::int64_t>());
  }
  if (v.is_number_float()) {
    const double d = v.get<double>();
    if (d >= 0 && d < 9.0e15 && d == std::floor(d)) return static_cast<std::size_t>(d);
  }
  return std::nullopt;
}

// A required extension that changes nothing an animation reads (materials, textures, lights,
// mesh compression and quantisation): the file can be read without it.
bool harmless_extension(std::string_view name) {
  for (const std::string_view prefix : {"KHR_materials_", "KHR_texture_", "EXT_texture_"}) {
    if (name.starts_with(prefix)) return true;
  }
  for (const std::string_view known :
       {"KHR_mesh_quantization", "KHR_draco_mesh_compression", "KHR_lights_punctual",
        "EXT_lights_image_based", "EXT_mesh_gpu_instancing"}) {
    if (name == known) return true;
  }
  return false;
}

// The checks tinygltf does not make, on the JSON before tinygltf reads buffers: each buffer's
// URI (refused paths, files that are missing or shorter than byteLength), and each buffer view
// inside its buffer. Returns false after an error.
bool check_json(const nlohmann::json& root, const Container& c, const std::string& base_dir,
                const LoadLimits& limits, FileAccess& access, ErrorSink& sink) {
  if (!root.is_object()) {
    sink.at(ErrorKind::type, "", "a glTF file is a JSON object");
    return false;
  }
  const std::size_t before = sink.count();
  const auto required = root.find("extensionsRequired");
  if (required != root.end() && required->is_array()) {
    for (std::size_t i = 0; i < required->size(); ++i) {
      const nlohmann::json& name = (*required)[i];
      if (name.is_string() && !harmless_extension(name.get_ref<const std::string&>())) {
        sink.at(ErrorKind::unsupported, "/extensionsRequired/" + std::to_string(i),
                "the file requires the extension " + in_quotes(name.get_ref<const std::string&>()) +
                    ", which this reader does not support");
      }
    }
  }
  std::vector<std::optional<std::size_t>> buffer_lengths;
  const auto buffers = root.find("buffers");
  if (buffers != root.end() && buffers->is_array()) {
    for (std::size_t i = 0; i < buffers->size(); ++i) {
      const nlohmann::json& b = (*buffers)[i];
      const std::string at = "/buffers/" + std::to_string(i);
      std::optional<std::size_t> length;
      if (b.is_object()) {
        const auto bl = b.find("byteLength");
        if (bl != b.end()) length = json_index(*bl);
      }
      buffer_lengths.push_back(length);
      if (!b.is_object() || !length) continue;  // tinygltf reports the type
      const auto uri_member = b.find("uri");
      if (uri_member == b.end() || !uri_member->is_string()) {
        if (!c.binary || i != 0) {
          sink.at(ErrorKind::missing, at,
                  "the buffer has no \"uri\" (only a glb's first buffer is its BIN chunk)");
        } else if (!c.has_bin) {
          sink.at(ErrorKind::missing, at, "the buffer has no \"uri\" and the glb has no BIN chunk");
        } else if (*length > c.bin_size) {
          sink.at(ErrorKind::range, at + "/byteLength",
                  "byteLength " + std::to_string(*length) +
                      " is more than the glb's BIN chunk of " + std::to_string(c.bin_size) +
                      " bytes");
        }
        continue;
      }
      const std::string& uri = uri_member->get_ref<const std::string&>();
      if (is_data_uri(uri)) {
        std::optional<std::size_t> size;
        for (const std::string_view prefix : kBufferDataPrefixes) {
          if (std::string_view(uri).starts_with(prefix)) {
            size = base64_size(std::string_view(uri).substr(prefix.size()));
            if (!size) sink.at(ErrorKind::syntax, at + "/uri", "the data URI is not valid base64");
            break;
          }
        }
        if (!size) {
          if (sink.count() == before) {
            sink.at(ErrorKind::unsupported, at + "/uri",
                    "a buffer's data URI must be \"data:application/octet-stream;base64,\" or "
                    "\"data:application/gltf-buffer;base64,\"");
          }
          continue;
        }
        if (*size < *length) {
          sink.at(ErrorKind::mismatch, at + "/uri",
                  "the data URI holds " + std::to_string(*size) + " bytes, byteLength is " +
                      std::to_string(*length));
        }
        continue;
      }
      const std::string decoded = percent_decoded(uri);
      const std::string why = refused_uri(decoded);
      if (!why.empty()) {
        sink.at(ErrorKind::unsupported, at + "/uri", "refused " + in_quotes(uri) + ": " + why);
        continue;
      }
      const std::string path = joined_path(base_dir, decoded);
      std::error_code ec;
      if (!std::filesystem::is_regular_file(path, ec)) {
        sink.at(ErrorKind::io, at + "/uri",
                "cannot read the buffer file " + in_quotes(path) + ": " +
                    (std::filesystem::exists(path, ec) ? "not a regular file" : "no such file"));
        continue;
      }
      const auto size = std::filesystem::file_size(path, ec);
      if (ec) {
        sink.at(ErrorKind::io, at + "/uri",
                "cannot read the buffer file " + in_quotes(path) + ": " + ec.message());
        continue;
      }
      if (size < *length) {
        sink.at(ErrorKind::mismatch, at + "/byteLength",
                "byteLength " + std::to_string(*length) + " but " + in_quotes(path) + " has " +
                    std::to_string(size) + " bytes");
        continue;
      }
      if (*length > limits.max_file_bytes) {
        sink.at(ErrorKind::limit, at + "/byteLength",
                "a buffer of " + std::to_string(*length) + " bytes is over the limit of " +
                    std::to_string(limits.max_file_bytes) + " (LoadLimits::max_file_bytes)");
        continue;
      }
      access.allowed[normal_path(path)] = *length;
    }
  }
  const auto views = root.find("bufferViews");
  if (views != root.end() && views->is_array()) {
    for (std::size_t i = 0; i < views->size(); ++i) {
      const nlohmann::json& v = (*views)[i];
      if (!v.is_object()) continue;
      const std::string at = "/bufferViews/" + std::to_string(i);
      const auto buffer = v.find("buffer");
      const auto byte_length = v.find("byteLength");
      if (buffer == v.end() || byte_length == v.end()) continue;  // tinygltf reports these
      const auto b = json_index(*buffer);
      const auto n = json_index(*byte_length);
      if (!b || !n) continue;
      if (*b >= buffer_lengths.size()) {
        sink.at(ErrorKind::missing, at + "/buffer",
                "buffer " + std::to_string(*b) + " does not exist (the file has " +
                    std::to_string(buffer_lengths.size()) + ")");
        continue;
      }
      std::size_t offset = 0;
      const auto o = v.find("byteOffset");
      if (o != v.end()) {
        const auto parsed = json_index(*o);
        if (!parsed) continue;
        offset = *parsed;
      }
      const auto& length = buffer_lengths[*b];
      if (length && (offset > *length || *n > *length - offset)) {
        sink.at(ErrorKind::range, at,
                "bytes " + std::to_string(offset) + ".." + std::to_string(offset + *n) +
                    " lie outside buffer " + std::to_string(*b) + " of " + std::to_string(*length) +
                    " bytes");
      }
    }
  }
  return sink.count() == before;
}

// --- After tinygltf: accessors ---

class Reader {
 public:
  Reader(const tinygltf::Model& model, ErrorSink& sink, const LoadLimits& limits)
      : model_(model), sink_(sink), limits_(limits) {}

  // The accessor's elements as doubles (count × components, in order), or nullopt after an
  // error. `expected_count` has been checked by the caller; `max_values` bounds what may be
  // allocated for an accessor without a buffer view.
  std::optional<std::vector<double>> read(std::size_t index) {
    const tinygltf::Accessor& a = model_.accessors[index];
    const std::string at = "/accessors/" + std::to_string(index);
    const std::size_t n = type_components(a.type);
    const std::size_t size = component_size(a.componentType);
    if (n == 0 || size == 0) {
      sink_.at(ErrorKind::unsupported, at, "unknown accessor type or component type");
      return std::nullopt;
    }
    if (a.count == 0) {
      sink_.at(ErrorKind::range, at + "/count", "an accessor has at least one element");
      return std::nullopt;
    }
    const std::size_t element = n * size;
    std::vector<double> out;
    if (a.bufferView >= 0) {
      const auto bytes = view_bytes(static_cast<std::size_t>(a.bufferView), at + "/bufferView");
      if (!bytes) return std::nullopt;
      const tinygltf::BufferView& view = model_.bufferViews[static_cast<std::size_t>(a.bufferView)];
      std::size_t stride = element;
      if (view.byteStride != 0) {
        stride = view.byteStride;
        if (stride < element) {
          sink_.at(ErrorKind::range, "/bufferViews/" + std::to_string(a.bufferView) + "/byteStride",
                   "byteStride " + std::to_string(stride) + " is less than the " +
                       std::to_string(element) + "-byte elements of accessor " +
                       std::to_string(index));
          return std::nullopt;
        }
      }
      // count ≥ 1; the product cannot overflow once count ≤ the view's bytes.
      if (a.byteOffset > bytes->size() || a.count > bytes->size() ||
          (a.count - 1) * stride + element > bytes->size() - a.byteOffset) {
        sink_.at(ErrorKind::range, at,
                 std::to_string(a.count) + " elements of " + std::to_string(element) +
                     " bytes from byteOffset " + std::to_string(a.byteOffset) + " (stride " +
                     std::to_string(stride) + ") lie outside buffer view " +
                     std::to_string(a.bufferView) + " of " + std::to_string(bytes->size()) +
                     " bytes");
        return std::nullopt;
      }
      out.resize(a.count * n);
      for (std::size_t e = 0; e < a.count; ++e) {
        const unsigned char* p = bytes->data() + a.byteOffset + e * stride;
        for (std::size_t k = 0; k < n; ++k) {
          out[e * n + k] = component_value(p + k * size, a.componentType);
        }
      }
    } else {
      if (!a.sparse.isSparse) {
        sink_.at(ErrorKind::missing, at, "the accessor has neither a bufferView nor sparse values");
        return std::nullopt;
      }
      if (a.count > max_values()) {
        sink_.at(ErrorKind::limit, at + "/count",
                 "count " + std::to_string(a.count) + " is over the limit");
        return std::nullopt;
      }
      out.assign(a.count * n, 0.0);
    }
    if (a.sparse.isSparse && !substitute(a, at, n, size, out)) return std::nullopt;
    return out;
  }

  std::size_t max_values() const { return limits_.max_points * 48; }

 private:
  // The bytes of a buffer view, checked inside its buffer.
  std::optional<std::span<const unsigned char>> view_bytes(std::size_t index,
                                                           const std::string& used_at) {
    if (index >= model_.bufferViews.size()) {
      sink_.at(ErrorKind::missing, used_at,
               "buffer view " + std::to_string(index) + " does not exist (the file has " +
                   std::to_string(model_.bufferViews.size()) + ")");
      return std::nullopt;
    }
    const tinygltf::BufferView& v = model_.bufferViews[index];
    const std::string at = "/bufferViews/" + std::to_string(index);
    if (v.buffer < 0 || static_cast<std::size_t>(v.buffer) >= model_.buffers.size()) {
      sink_.at(ErrorKind::missing, at + "/buffer",
               "buffer " + std::to_string(v.buffer) + " does not exist (the file has " +
                   std::to_string(model_.buffers.size()) + ")");
      return std::nullopt;
    }
    const std::vector<unsigned char>& data =
        model_.buffers[static_cast<std::size_t>(v.buffer)].data;
    if (v.byteOffset > data.size() || v.byteLength > data.size() - v.byteOffset) {
      sink_.at(ErrorKind::range, at,
               "bytes " + std::to_string(v.byteOffset) + ".." +
                   std::to_string(v.byteOffset + v.byteLength) + " lie outside buffer " +
                   std::to_string(v.buffer) + " of " + std::to_string(data.size()) + " bytes");
      return std::nullopt;
    }
    return std::span<const unsigned char>(data.data() + v.byteOffset, v.byteLength);
  }

  bool substitute(const tinygltf::Accessor& a, const std::string& at, std::size_t n,
                  std::size_t size, std::vector<double>& out) {
    const auto& s = a.sparse;
    if (s.count < 1 || static_cast<std::size_t>(s.count) > a.count) {
      sink_.at(ErrorKind::range, at + "/sparse/count",
               "sparse count " + std::to_string(s.count) +
                   " must be between 1 and the accessor's count " + std::to_string(a.count));
      return false;
    }
    const std::size_t count = static_cast<std::size_t>(s.count);
    const int itype = s.indices.componentType;
    if (itype != kUnsignedByte && itype != kUnsignedShort && itype != kUnsignedInt) {
      sink_.at(ErrorKind::unsupported, at + "/sparse/indices/componentType",
               "sparse indices must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT, got " +
                   component_type_name(itype));
      return false;
    }
    if (s.indices.bufferView < 0 || s.values.bufferView < 0 || s.indices.byteOffset < 0 ||
        s.values.byteOffset < 0) {
      sink_.at(ErrorKind::range, at + "/sparse", "a sparse bufferView or byteOffset is negative");
      return false;
    }
    const auto ibytes = view_bytes(static_cast<std::size_t>(s.indices.bufferView),
                                   at + "/sparse/indices/bufferView");
    if (!ibytes) return false;
    const std::size_t isize = component_size(itype);
    const std::size_t ioffset = static_cast<std::size_t>(s.indices.byteOffset);
    if (ioffset > ibytes->size() || count * isize > ibytes->size() - ioffset) {
      sink_.at(ErrorKind::range, at + "/sparse/indices",
               std::to_string(count) + " indices from byteOffset " + std::to_string(ioffset) +
                   " lie outside buffer view " + std::to_string(s.indices.bufferView) + " of " +
                   std::to_string(ibytes->size()) + " bytes");
      return false;
    }
    const auto vbytes =
        view_bytes(static_cast<std::size_t>(s.values.bufferView), at + "/sparse/values/bufferView");
    if (!vbytes) return false;
    const std::size_t voffset = static_cast<std::size_t>(s.values.byteOffset);
    const std::size_t element = n * size;
    if (voffset > vbytes->size() || count * element > vbytes->size() - voffset) {
      sink_.at(ErrorKind::range, at + "/sparse/values",
               std::to_string(count) + " values from byteOffset " + std::to_string(voffset) +
                   " lie outside buffer view " + std::to_string(s.values.bufferView) + " of " +
                   std::to_string(vbytes->size()) + " bytes");
      return false;
    }
    std::size_t previous = 0;
    for (std::size_t k = 0; k < count; ++k) {
      const std::size_t index = read_index(ibytes->data() + ioffset + k * isize, itype);
      if (index >= a.count || (k > 0 && index <= previous)) {
        sink_.at(
            index >= a.count ? ErrorKind::range : ErrorKind::order, at + "/sparse/indices",
            "index " + std::to_string(k) + " (" + std::to_string(index) + ") " +
                (index >= a.count ? "is not below the accessor's count " + std::to_string(a.count)
                                  : "is not after the previous index " + std::to_string(previous)) +
                ": sparse indices must be strictly increasing");
        return false;
      }
      previous = index;
      for (std::size_t c = 0; c < n; ++c) {
        out[index * n + c] =
            component_value(vbytes->data() + voffset + k * element + c * size, a.componentType);
      }
    }
    return true;
  }

  const tinygltf::Model& model_;
  ErrorSink& sink_;
  const LoadLimits& limits_;
};

enum class Path { translation, rotation, scale, weights };

struct PathInfo {
  std::string_view name;
  int accessor_type;
  ValueType value_type;
};

constexpr PathInfo kPaths[] = {
    {"translation", TINYGLTF_TYPE_VEC3, ValueType::vec3},
    {"rotation", TINYGLTF_TYPE_VEC4, ValueType::quat},
    {"scale", TINYGLTF_TYPE_VEC3, ValueType::vec3},
    {"weights", TINYGLTF_TYPE_SCALAR, ValueType::scalar},
};

bool allowed_component_type(Path path, int type) {
  if (type == kFloat) return true;
  if (path == Path::translation || path == Path::scale) return false;
  return type == kByte || type == kUnsignedByte || type == kShort || type == kUnsignedShort;
}

std::string allowed_names(Path path) {
  if (path == Path::translation || path == Path::scale) return "FLOAT";
  return "FLOAT, or normalized BYTE, UNSIGNED_BYTE, SHORT or UNSIGNED_SHORT";
}

// Node names as tracks name them: the node's name, node<i> when it has none, and #<i>
// appended to a name an earlier node already has.
std::vector<std::string> node_names(const tinygltf::Model& model) {
  std::vector<std::string> out;
  std::set<std::string> used;
  for (std::size_t i = 0; i < model.nodes.size(); ++i) {
    std::string name = model.nodes[i].name;
    if (name.empty()) name = "node" + std::to_string(i);
    if (used.count(name) > 0) name += "#" + std::to_string(i);
    used.insert(name);
    out.push_back(std::move(name));
  }
  return out;
}

// The number of morph targets a node's weights animate.
std::optional<std::size_t> morph_targets(const tinygltf::Model& model, const tinygltf::Node& node) {
  if (node.mesh < 0 || static_cast<std::size_t>(node.mesh) >= model.meshes.size()) {
    return std::nullopt;
  }
  const tinygltf::Mesh& mesh = model.meshes[static_cast<std::size_t>(node.mesh)];
  std::size_t n = mesh.weights.size();
  for (const tinygltf::Primitive& p : mesh.primitives) n = std::max(n, p.targets.size());
  if (n == 0) return std::nullopt;
  return n;
}

// tinygltf's messages, one located error per line: each says how the file fails to be glTF,
// which is a syntax error of the format.
void report_lines(const std::string& text, std::string_view prefix, ErrorSink& sink,
                  bool skip_images) {
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    // Warnings about images, and the "File not found" of an external image (a buffer's
    // missing file is an error, reported before tinygltf runs), are not about animations.
    const bool image = line.find("image") != std::string::npos ||
                       line.find("Image") != std::string::npos ||
                       line.starts_with("File not found");
    if (!line.empty() && !(skip_images && image))
      sink.at(ErrorKind::syntax, "", std::string(prefix) + line);
    start = end + 1;
  }
}

// A glTF animation sampler's keys as read (input times, output values, interpolation); for
// weights each element holds one value per morph target.
using AnimationSamplerKeys = PropertyKeys;

class Mapper {
 public:
  Mapper(const tinygltf::Model& model, ErrorSink& sink, const LoadLimits& limits)
      : model_(model), sink_(sink), limits_(limits), reader_(model, sink, limits) {}

  std::optional<Scene> run(std::size_t animation_index) {
    const tinygltf::Animation& animation = model_.animations[animation_index];
    const std::string at = "/animations/" + std::to_string(animation_index);
    const std::vector<std::string> names = node_names(model_);
    Scene scene;
    scene.version = 2;
    scene.name = animation.name;
    scene.fps = 30.0;
    scene.loop = false;
    std::set<std::pair<std::size_t, std::string>> targets;
    std::set<std::string> channel_names;
    double last = 0.0;
    const std::size_t before = sink_.count();
    for (std::size_t c = 0; c < animation.channels.size() && !sink_.stopped(); ++c) {
      const tinygltf::AnimationChannel& channel = animation.channels[c];
      const std::string cat = at + "/channels/" + std::to_string(c);
      if (channel.target_node < 0) continue;  // no node: the specification ignores the channel
      const auto node = static_cast<std::size_t>(channel.target_node);
      if (node >= model_.nodes.size()) {
        sink_.at(ErrorKind::missing, cat + "/target/node",
                 "node " + std::to_string(node) + " does not exist (the file has " +
                     std::to_string(model_.nodes.size()) + ")");
        continue;
      }
      std::optional<Path> path;
      for (std::size_t p = 0; p < std::size(kPaths); ++p) {
        if (channel.target_path == kPaths[p].name) path = static_cast<Path>(p);
      }
      if (!path) {
        sink_.at(ErrorKind::unknown_name, cat + "/target/path",
                 "unknown path " + in_quotes(channel.target_path) +
                     " (translation, rotation, scale or weights)");
        continue;
      }
      if (!targets.insert({node, channel.target_path}).second) {
        sink_.at(ErrorKind::duplicate, cat + "/target",
                 "node " + std::to_string(node) + "'s " + channel.target_path +
                     " is animated by an earlier channel already");
        continue;
      }
      if (channel.sampler < 0 ||
          static_cast<std::size_t>(channel.sampler) >= animation.samplers.size()) {
        sink_.at(ErrorKind::missing, cat + "/sampler",
                 "sampler " + std::to_string(channel.sampler) +
                     " does not exist (the animation has " +
                     std::to_string(animation.samplers.size()) + ")");
        continue;
      }
      std::size_t targets_count = 1;
      if (*path == Path::weights) {
        const auto n = morph_targets(model_, model_.nodes[node]);
        if (!n) {
          sink_.at(ErrorKind::conflict, cat + "/target/node",
                   "weights animate a node whose mesh has morph targets; node " +
                       std::to_string(node) + " has none");
          continue;
        }
        targets_count = *n;
      }
      const std::string sat = at + "/samplers/" + std::to_string(channel.sampler);
      const auto data = sampler(animation.samplers[static_cast<std::size_t>(channel.sampler)], sat,
                                *path, targets_count);
      if (!data) continue;
      last = std::max(last, data->times.back());
      add_channels(scene, names[node], *path, targets_count, *data, channel_names, cat);
    }
    if (sink_.count() != before) return std::nullopt;
    if (scene.channels.empty()) {
      sink_.at(ErrorKind::missing, at + "/channels",
               "the animation has no channel that targets a node");
      return std::nullopt;
    }
    scene.duration = last > 0.0 ? last : 1.0 / scene.fps;
    return scene;
  }

 private:
  std::optional<AnimationSamplerKeys> sampler(const tinygltf::AnimationSampler& s,
                                              const std::string& at, Path path,
                                              std::size_t targets_count) {
    AnimationSamplerKeys out;
    if (s.interpolation.empty() || s.interpolation == "LINEAR") {
      out.interp = Interp::linear;
    } else if (s.interpolation == "STEP") {
      out.interp = Interp::held;
    } else if (s.interpolation == "CUBICSPLINE") {
      out.interp = Interp::hermite;
      out.cubic = true;
    } else {
      sink_.at(
          ErrorKind::unknown_name, at + "/interpolation",
          "unknown interpolation " + in_quotes(s.interpolation) + " (LINEAR, STEP or CUBICSPLINE)");
      return std::nullopt;
    }
    // Input: SCALAR FLOAT times, finite, non-negative, strictly increasing.
    const auto input = accessor_index(s.input, at + "/input");
    if (!input) return std::nullopt;
    const tinygltf::Accessor& in = model_.accessors[*input];
    if (in.type != TINYGLTF_TYPE_SCALAR || in.componentType != kFloat) {
      sink_.at(ErrorKind::type, at + "/input",
               "key times are a SCALAR FLOAT accessor; accessor " + std::to_string(*input) +
                   " is " + type_name(in.type) + " " + component_type_name(in.componentType));
      return std::nullopt;
    }
    if (in.count > limits_.max_points) {
      sink_.at(ErrorKind::limit, at + "/input",
               std::to_string(in.count) + " keys are over the limit of " +
                   std::to_string(limits_.max_points) + " (LoadLimits::max_points)");
      return std::nullopt;
    }
    auto times = reader_.read(*input);
    if (!times) return std::nullopt;
    for (std::size_t k = 0; k < times->size(); ++k) {
      const double t = (*times)[k];
      if (!std::isfinite(t)) {
        sink_.at(ErrorKind::range, at + "/input",
                 "time " + std::to_string(k) + " is " + number(t) + ": key times must be finite");
        return std::nullopt;
      }
      if (t < 0.0) {
        sink_.at(
            ErrorKind::range, at + "/input",
            "time " + std::to_string(k) + " is " + number(t) + ": key times must not be negative");
        return std::nullopt;
      }
      if (k > 0 && !(t > (*times)[k - 1])) {
        sink_.at(ErrorKind::order, at + "/input",
                 "time " + std::to_string(k) + " (" + number(t) + ") is not after time " +
                     std::to_string(k - 1) + " (" + number((*times)[k - 1]) +
                     "): key times must be strictly increasing");
        return std::nullopt;
      }
    }
    if (out.cubic && times->size() < 2) {
      sink_.at(
          ErrorKind::missing, at + "/input",
          "CUBICSPLINE needs at least two keys, the sampler has " + std::to_string(times->size()));
      return std::nullopt;
    }
    out.times = std::move(*times);
    // Output: the path's accessor type and component types, count = keys (× 3) × targets.
    const auto output = accessor_index(s.output, at + "/output");
    if (!output) return std::nullopt;
    const tinygltf::Accessor& o = model_.accessors[*output];
    const PathInfo& info = kPaths[static_cast<std::size_t>(path)];
    if (o.type != info.accessor_type) {
      if (path == Path::rotation && o.type == TINYGLTF_TYPE_VEC3) {
        sink_.at(ErrorKind::type, at + "/output",
                 "a rotation has 4 components (a quaternion x, y, z, w), "
                 "accessor " +
                     std::to_string(*output) + " is VEC3");
      } else {
        sink_.at(ErrorKind::type, at + "/output",
                 std::string(info.name) + " needs a " + type_name(info.accessor_type) +
                     " accessor, accessor " + std::to_string(*output) + " is " + type_name(o.type));
      }
      return std::nullopt;
    }
    if (!allowed_component_type(path, o.componentType)) {
      sink_.at(ErrorKind::type, at + "/output",
               std::string(info.name) + " values are " + allowed_names(path) + "; accessor " +
                   std::to_string(*output) + " is " + component_type_name(o.componentType));
      return std::nullopt;
    }
    if (o.componentType != kFloat && !o.normalized) {
      sink_.at(ErrorKind::unsupported, at + "/output",
               "accessor " + std::to_string(*output) + " holds " +
                   component_type_name(o.componentType) + " without \"normalized\": true, which " +
                   std::string(info.name) + " values need");
      return std::nullopt;
    }
    const std::size_t per_key = (out.cubic ? 3 : 1) * targets_count;
    const std::size_t expected = out.times.size() * per_key;
    if (o.count != expected) {
      sink_.at(ErrorKind::mismatch, at + "/output",
               std::to_string(o.count) + " output elements for " +
                   std::to_string(out.times.size()) + " key times; expected " +
                   std::to_string(expected) + " (" + std::to_string(out.times.size()) +
                   (out.cubic ? " × 3 for CUBICSPLINE: in-tangent, value, out-tangent" : "") +
                   (targets_count > 1 || path == Path::weights
                        ? " × " + std::to_string(targets_count) + " morph targets"
                        : "") +
                   ")");
      return std::nullopt;
    }
    if (expected * type_components(o.type) > reader_.max_values()) {
      sink_.at(ErrorKind::limit, at + "/output", "too many output values");
      return std::nullopt;
    }
    auto values = reader_.read(*output);
    if (!values) return std::nullopt;
    const std::size_t n = type_components(o.type);
    for (std::size_t k = 0; k < values->size(); ++k) {
      if (!std::isfinite((*values)[k])) {
        sink_.at(ErrorKind::range, at + "/output",
                 "element " + std::to_string(k / n) + " component " + std::to_string(k % n) +
                     " is " + number((*values)[k]) + ": values must be finite");
        return std::nullopt;
      }
    }
    if (path == Path::rotation) {
      for (std::size_t k = 0; k < out.times.size(); ++k) {
        const std::size_t e = out.cubic ? 3 * k + 1 : k;
        double sum = 0.0;
        for (std::size_t c = 0; c < 4; ++c) sum += (*values)[e * 4 + c] * (*values)[e * 4 + c];
        if (!(sum > 0.0)) {
          sink_.at(ErrorKind::range, at + "/output",
                   "key " + std::to_string(k) + " (element " + std::to_string(e) +
                       ") is a quaternion of zero length");
          return std::nullopt;
        }
      }
    }
    out.values = std::move(*values);
    return out;
  }

  std::optional<std::size_t> accessor_index(int index, const std::string& at) {
    if (index < 0 || static_cast<std::size_t>(index) >= model_.accessors.size()) {
      sink_.at(ErrorKind::missing, at,
               "accessor " + std::to_string(index) + " does not exist (the file has " +
                   std::to_string(model_.accessors.size()) + ")");
      return std::nullopt;
    }
    return static_cast<std::size_t>(index);
  }

  void add_channels(Scene& scene, const std::string& node, Path path, std::size_t targets_count,
                    const AnimationSamplerKeys& data, std::set<std::string>& used,
                    const std::string& at) {
    const PathInfo& info = kPaths[static_cast<std::size_t>(path)];
    const std::string track = node + "." + std::string(info.name);
    if (path != Path::weights) {
      add_property(scene, track, info.value_type, data, Extrapolation::hold, Extrapolation::hold,
                   used, limits_, at, sink_);
      return;
    }
    // Weights: one float channel NODE.weights.J per target, the targets interleaved in each
    // element.
    if (scene.channels.size() + targets_count > limits_.max_channels) {
      sink_.at(ErrorKind::limit, at,
               "more than " + std::to_string(limits_.max_channels) +
                   " channels (LoadLimits::max_channels)");
      return;
    }
    for (std::size_t j = 0; j < targets_count; ++j) {
      AnimationSamplerKeys target{data.times, {}, data.interp, data.cubic};
      target.values.reserve(data.values.size() / targets_count);
      for (std::size_t e = j; e < data.values.size(); e += targets_count) {
        target.values.push_back(data.values[e]);
      }
      if (!add_property(scene, track + "." + std::to_string(j), ValueType::scalar, target,
                        Extrapolation::hold, Extrapolation::hold, used, limits_, at, sink_)) {
        return;
      }
    }
  }

  const tinygltf::Model& model_;
  ErrorSink& sink_;
  const LoadLimits& limits_;
  Reader reader_;
};

// The line and column (1-based, the column in bytes) of a byte offset.
std::pair<std::size_t, std::size_t> line_column(std::string_view text, std::size_t offset) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {line, column};
}

SceneLoad load(std::string_view bytes, const std::string& base_dir, const GltfOptions& options,
               const LoadLimits& limits, ErrorSink& sink) {
  SceneLoad out;
  if (bytes.size() > limits.max_file_bytes) {
    sink.at(ErrorKind::limit, "",
            "the file is over the limit of " + std::to_string(limits.max_file_bytes) +
                " bytes (LoadLimits::max_file_bytes)");
    return out;
  }
  const auto container = read_container(bytes, sink);
  if (!container) return out;
  if (json_depth(container->json) > limits.max_depth) {
    sink.at(ErrorKind::limit, "",
            "JSON nested deeper than " + std::to_string(limits.max_depth) +
                " levels (LoadLimits::max_depth)");
    return out;
  }
  nlohmann::json root;
  try {
    root = nlohmann::json::parse(container->json.begin(), container->json.end());
  } catch (const nlohmann::json::parse_error& e) {
    std::string message = e.what();
    const std::size_t colon = message.find(": ", message.find("parse error"));
    if (colon != std::string::npos) message = message.substr(colon + 2);
    if (container->binary) {
      sink.at(ErrorKind::syntax, "", "the glb's JSON chunk is not valid JSON: " + message);
    } else {
      const auto [line, column] = line_column(container->json, e.byte > 0 ? e.byte - 1 : 0);
      sink.at_line(ErrorKind::syntax, line, column, "not valid JSON: " + message);
    }
    return out;
  }
  FileAccess access;
  if (!check_json(root, *container, base_dir, limits, access, sink)) return out;
  root = nlohmann::json();  // tinygltf parses again

  tinygltf::TinyGLTF gltf;
  gltf.SetImageLoader(&ignore_image, nullptr);
  gltf.SetFsCallbacks({&fs_file_exists, &fs_expand, &fs_read, &fs_write, &access});
  gltf.SetStoreOriginalJSONForExtrasAndExtensions(false);
  tinygltf::Model model;
  std::string err, warn;
  bool loaded = false;
  if (container->binary) {
    loaded = gltf.LoadBinaryFromMemory(&model, &err, &warn,
                                       reinterpret_cast<const unsigned char*>(bytes.data()),
                                       static_cast<unsigned int>(bytes.size()), base_dir);
  } else {
    loaded = gltf.LoadASCIIFromString(&model, &err, &warn, bytes.data(),
                                      static_cast<unsigned int>(bytes.size()), base_dir);
  }
  const std::size_t before = sink.count();
  report_lines(err, "glTF: ", sink, false);
  report_lines(warn, "glTF: ", sink, true);
  if (!loaded && sink.count() == before)
    sink.at(ErrorKind::syntax, "", "glTF: the file could not be read");
  if (!loaded || sink.count() != before) return out;

  for (const tinygltf::Animation& a : model.animations) out.animations.push_back(a.name);
  const auto animation = pick_animation(out.animations, options.animation, "/animations", sink);
  if (!animation) return out;
  Mapper mapper(model, sink, limits);
  out.scene = mapper.run(*animation);
  return out;
}

}  // namespace

bool looks_like_gltf(std::string_view bytes) {
  if (bytes.size() >= 4 && bytes.substr(0, 4) == "glTF") return true;
  std::size_t i = 0;
  if (bytes.starts_with("\xEF\xBB\xBF")) i = 3;
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  while (i < bytes.size() && space(bytes[i])) ++i;
  if (i >= bytes.size() || bytes[i] != '{') return false;
  // Walk the text: at depth 1, a string followed by ':' is a member name.
  std::size_t depth = 0;
  for (; i < bytes.size(); ++i) {
    const char c = bytes[i];
    if (c == '"') {
      const std::size_t start = i + 1;
      for (++i; i < bytes.size() && bytes[i] != '"'; ++i) {
        if (bytes[i] == '\\') ++i;
      }
      if (i >= bytes.size()) return false;
      if (depth == 1) {
        const std::string_view key = bytes.substr(start, i - start);
        std::size_t j = i + 1;
        while (j < bytes.size() && space(bytes[j])) ++j;
        if (j < bytes.size() && bytes[j] == ':' && key == "asset") return true;
      }
    } else if (c == '{' || c == '[') {
      ++depth;
    } else if (c == '}' || c == ']') {
      if (depth == 0) return false;
      if (--depth == 0) return false;
    }
  }
  return false;
}

std::optional<std::string> not_gltf(std::string_view bytes, std::string_view path) {
  const auto named = [&](std::string_view ext) {
    if (path.size() < ext.size()) return false;
    const std::string_view end = path.substr(path.size() - ext.size());
    return std::equal(end.begin(), end.end(), ext.begin(), [](char a, char b) {
      return std::tolower(static_cast<unsigned char>(a)) == b;
    });
  };
  if (looks_like_gltf(bytes)) return std::nullopt;  // whatever its name
  if (named(".glb")) {
    std::string start;
    for (std::size_t i = 0; i < std::min<std::size_t>(bytes.size(), 4); ++i) {
      char hex[4];
      std::snprintf(hex, sizeof hex, "%s%02X", i ? " " : "", static_cast<unsigned char>(bytes[i]));
      start += hex;
    }
    return "not a glTF file: a .glb starts with the magic \"glTF\" (67 6C 54 46), this file " +
           (bytes.empty() ? std::string("is empty") : "starts with " + start);
  }
  if (named(".gltf")) {
    std::size_t i = bytes.starts_with("\xEF\xBB\xBF") ? 3 : 0;
    while (i < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[i]))) ++i;
    if (i >= bytes.size() || bytes[i] != '{') {
      return std::string("not a glTF file: a .gltf is a JSON object with an \"asset\" member, ") +
             (i >= bytes.size() ? "this file is empty" : "this file does not start with '{'");
    }
  }
  return std::nullopt;
}

SceneLoad load_gltf(std::string_view bytes, std::string_view file, const std::string& base_dir,
                    const GltfOptions& options, const LoadLimits& limits) {
  SceneLoad out;
  ErrorSink sink(out.errors, file, limits.max_errors);
  try {
    SceneLoad loaded = load(bytes, base_dir, options, limits, sink);
    if (out.errors.empty()) out.scene = std::move(loaded.scene);
    out.animations = std::move(loaded.animations);
    if (!out.scene && out.errors.empty()) sink.at(ErrorKind::io, "", "the file could not be read");
  } catch (const std::bad_alloc&) {
    throw;  // out of memory is the caller's to report, as what it is
  } catch (const std::exception& e) {
    out.scene.reset();
    out.errors.push_back({ErrorKind::limit, std::string(file), 0, 0, "",
                          std::string("cannot read the glTF file: ") + e.what()});
  } catch (...) {
    out.scene.reset();
    out.errors.push_back({ErrorKind::io, std::string(file), 0, 0, "", "cannot read the glTF file"});
  }
  return out;
}

}  // namespace animcurve::detail
