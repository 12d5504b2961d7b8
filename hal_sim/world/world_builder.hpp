#pragma once
#include <string>

#include "estimation/render/scene.hpp"
#include "hal_sim/world/world_spec.hpp"

namespace robot::sim {

// Directory with the photographs textures may name (Debian's opencv-doc examples).
std::string default_image_dir();

// Builds the static scene (textures, floor, walls, boxes, posters, stairs). Throws
// std::runtime_error naming the texture or image that is missing or unreadable.
render::Scene build_world(const WorldSpec& spec, const std::string& image_dir = default_image_dir());

// Index of a named texture in spec.textures; throws if unknown.
int texture_index(const WorldSpec& spec, const std::string& name);

}  // namespace robot::sim
