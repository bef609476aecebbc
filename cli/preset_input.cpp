#include "preset_input.hpp"

#include <map>

namespace cli {
namespace {
std::map<std::string, PresetInput>& presets() {
  static std::map<std::string, PresetInput> m;
  return m;
}
}  // namespace

PresetInput& preset_input(const std::string& path) { return presets()[path]; }

const PresetInput* find_preset_input(const std::string& path) {
  const auto it = presets().find(path);
  return it == presets().end() ? nullptr : &it->second;
}

}  // namespace cli
