// World files for the simulator (`vsonar sim --world FILE`, docs/worlds.md):
// YAML describing the floor, walls, objects and walking robots, read strictly
// (unknown keys, degenerate or overlapping shapes, an object on the robot's
// start are errors that name the entry).
#pragma once

#include <string>
#include <vector>

#include "vsonar/result.hpp"
#include "vsonar/sim/closed_loop.hpp"

namespace vsonar::io {

struct LoadedWorld {
  sim::World world;
  std::vector<std::string> warnings;  // what was accepted but may surprise
};

// Reads a world file and builds it; `seed` places its random clutter (if it
// asks for any). `robot` gives the footprint that must be clear at the start.
Result<LoadedWorld> loadWorld(const std::string& path, unsigned seed,
                              const sim::RobotOptions& robot = {});

// The same from YAML text (`origin` names it in messages).
Result<LoadedWorld> parseWorld(const std::string& yaml, const std::string& origin, unsigned seed,
                               const sim::RobotOptions& robot = {});

}  // namespace vsonar::io
