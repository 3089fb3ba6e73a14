// What the fuzz harnesses share: the loaders read files, so each input is written under the name
// a loader expects into a scratch folder of this process (removed at exit).
#pragma once

#include <stdlib.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.hpp"

namespace cosmos::fuzz {

inline const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    std::string pattern = (std::filesystem::temp_directory_path() / "cosmos_fuzz_XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) std::abort();
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(scratch(), ignored);
    });
    return std::filesystem::path(pattern);
  }();
  return dir;
}

/// Writes `text` to scratch()/name; returns its path.
inline std::string write(const std::string& name, const std::string& text) {
  const std::filesystem::path p = scratch() / name;
  std::ofstream(p, std::ios::binary | std::ios::trunc) << text;
  return p.string();
}

inline std::string text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// Links every folder of worlds/ (robots, meshes, maps, common, states) into the scratch folder,
/// once, so that a world or URDF written there finds the bundled files as in worlds/.
inline void linkWorldsFolders() {
  static const bool linked = [] {
    for (const auto& entry : std::filesystem::directory_iterator(COSMOS_WORLDS_DIR)) {
      if (entry.is_directory()) {
        std::filesystem::create_directory_symlink(entry.path(),
                                                  scratch() / entry.path().filename());
      }
    }
    return true;
  }();
  (void)linked;
}

/// Runs f(): a LoadError is bad input reported with its place, which is what cosmos promises; any
/// other exception escapes, and libFuzzer reports it as a crash.
template <typename F>
void load(F&& f) {
  try {
    f();
  } catch (const LoadError&) {
  }
}

}  // namespace cosmos::fuzz
