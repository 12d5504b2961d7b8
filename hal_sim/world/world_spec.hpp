#pragma once
// A scenario's world, as plain data: textures, static geometry, actors and lighting over time.
// Parsed from the scenario YAML by app/config; built into a render::Scene by build_world().
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "estimation/render/procedural_texture.hpp"

namespace robot::sim {

struct TextureSpec {
  std::string name;
  std::string image;  // photograph (file name in the image directory), or empty for procedural
  render::ProceduralTextureParams procedural;
  double texels_per_m = 200;
};

struct WallSpec {
  std::array<double, 2> from_m{}, to_m{};
  double height_m = 2.5;
  std::string texture;
};

struct BoxSpec {
  std::array<double, 3> centre_m{};  // z of the centre; boxes usually stand on the floor
  std::array<double, 3> size_m{0.5, 0.5, 0.5};
  double yaw_rad = 0;
  std::string texture;
};

struct PosterSpec {
  std::array<double, 3> centre_m{};
  std::array<double, 2> size_m{1.0, 0.75};
  double facing_yaw_rad = 0;  // direction the picture faces
  std::string texture;
};

struct StairsSpec {
  std::array<double, 2> start_m{};
  double direction_yaw_rad = 0;
  int steps = 5;
  double rise_m = 0.17, run_m = 0.28, width_m = 1.2;
  std::string texture;
};

// A person: legs, torso, arms and head as textured boxes, walking a path with pauses. A person who
// yields to the robot does what people crossing in front of a robot do: they stop short of it and
// walk on when the way is clear (PedestrianYielding), keeping personal_space_m between their body and
// the robot's footprint. Off, they walk their script into whatever is there.
struct PersonSpec {
  std::string texture;
  double height_m = 1.75;
  double speed_mps = 1.0;
  double start_s = 0;
  std::vector<std::array<double, 3>> path;  // x, y, pause at that point (s)
  bool loop = false;
  bool yields_to_robot = true;
  double personal_space_m = 0.5;
};

// A chain of links: joint 0 turns the arm about the vertical at its base, joint l + 1 pitches link l
// about its horizontal axis, so an arm with joints (yaw, shoulder, elbow) has two links.
struct ArmJointSpec {
  double offset_rad = 0, amplitude_rad = 0.5, period_s = 6, phase_rad = 0;
};
struct ArmSpec {
  std::array<double, 3> base_m{};
  double base_yaw_rad = 0;
  std::vector<double> link_lengths_m{0.3, 0.25, 0.2};
  double link_width_m = 0.06;
  std::vector<ArmJointSpec> joints;
  std::string texture;
};

// A box that moves back and forth between two points (a car or a cart crossing the view).
struct MoverSpec {
  std::array<double, 2> from_m{}, to_m{};
  std::array<double, 3> size_m{1.0, 0.5, 1.2};
  double speed_mps = 1.5;
  double start_s = 0;
  double pause_s = 2;
  std::string texture;
};

struct LightKey {
  double at_s = 0;
  double gain = 1.0;
  double offset = 0;
};

struct WorldSpec {
  std::vector<TextureSpec> textures;
  std::string floor_texture;
  std::array<double, 2> floor_min_m{-10, -10}, floor_max_m{10, 10};
  std::string ceiling_texture;  // empty: open sky
  double ceiling_height_m = 2.6;
  float background_albedo = 0.8F;
  std::vector<WallSpec> walls;
  std::vector<BoxSpec> boxes;
  std::vector<PosterSpec> posters;
  std::vector<StairsSpec> stairs;
  std::vector<PersonSpec> people;
  std::vector<ArmSpec> arms;
  std::vector<MoverSpec> movers;
  std::vector<LightKey> lighting;  // piecewise linear gain/offset over time
};

}  // namespace robot::sim
