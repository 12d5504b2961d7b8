#pragma once
// `robot reconstruct FILE.mcap [--json] [--map map.png] [--cloud points.ply] [--scenario NAME]`
// and `robot reconstruct --images DIR --poses FILE --calib FILE [--cloud points.ply] [--json]`.
namespace robot::app {
int reconstruct_command(int argc, char** argv);
}
