// Channels by name: the lookup every front end (the command, the Python module, the scene
// loader's LoadedChannels) uses, and its message for a name that is not there.
#include <animcurve/channels/channel.hpp>

#include <string_view>
#include <vector>

namespace animcurve {

std::optional<std::size_t> find_channel(std::span<const Channel> channels, std::string_view name) {
  for (std::size_t i = 0; i < channels.size(); ++i) {
    if (channels[i].name() == name) return i;
  }
  return std::nullopt;
}

std::string unknown_channel_message(std::span<const Channel> channels, std::string_view name) {
  constexpr std::size_t kListed = 20;
  std::vector<std::string_view> names;
  names.reserve(channels.size());
  for (const Channel& c : channels) names.push_back(c.name());
  std::string message = "the scene has no channel '" + std::string(name) + "'";
  if (channels.empty()) return message + " (it has no channels)";
  if (const std::string_view best = closest_name(name, names); !best.empty()) {
    message += "; did you mean '" + std::string(best) + "'?";
  }
  message += " (it has: ";
  for (std::size_t k = 0; k < names.size() && k < kListed; ++k) {
    message += (k ? ", " : "") + std::string(names[k]);
  }
  if (names.size() > kListed) message += ", ...";
  return message + ")";
}

}  // namespace animcurve
