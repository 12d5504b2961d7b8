#pragma once
// `robot devices [--json] [--root DIR] [--no-gige]`: the cameras, ToF camera, serial ports and CAN
// interfaces on this machine, each with the robot-file lines that would use it, and what was looked
// for. Exit 0 (finding nothing is an answer), 2 on bad arguments.
namespace robot::app {

int devices_command(int argc, char** argv);

}  // namespace robot::app
