#pragma once
#include <stdexcept>
#include <string>

#include "estimation/render/scene.hpp"
#include "hal_sim/world/world_spec.hpp"

namespace robot::sim {

// A world that cannot be built from its description (unknown texture, unreadable image).
struct WorldError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Directory with the photographs textures may name (Debian's opencv-doc examples).
std::string default_image_dir();

// Builds the static scene (textures, floor, walls, boxes, posters, stairs). Throws WorldError
// naming the texture or image that is missing or unreadable.
render::Scene build_world(const WorldSpec& spec, const std::string& image_dir = default_image_dir());

// Index of a named texture in spec.textures; throws WorldError if unknown.
int texture_index(const WorldSpec& spec, const std::string& name);

}  // namespace robot::sim
