#pragma once
// robot track-arm FILE.mcap --arm N [--json] [--model FILE] [--link-length-error F]
//   [--initial-error-deg D] [--plot P.png] [--out DIR]
// Runs the articulated tracker on a recording's mono camera and compares it with the recorded
// joint angles (and link lengths).
namespace robot::app {

int track_arm_command(int argc, char** argv);

}  // namespace robot::app
