// The problems of a world file that must not load, each formatted `file:line:column: message`.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "app/world/world.hpp"

namespace cosmos::test {

inline std::vector<std::string> problemsOf(const std::string& path) {
  try {
    loadWorld(path);
  } catch (const WorldError& e) {
    std::vector<std::string> out;
    for (const Problem& p : e.problems()) out.push_back(p.format());
    return out;
  }
  ADD_FAILURE() << path << " loaded without problems";
  return {};
}

}  // namespace cosmos::test
