#pragma once
// robot calibrate --images 'GLOB' [--right 'GLOB'] --board COLSxROWS --square M [--out FILE.yaml]
//                 [--corners FILE.png] [--role NAME] [--json]
namespace robot::app {
int calibrate_command(int argc, char** argv);
}
