#pragma once
// Pieces of ros2msg schema text shared by the message types: the separator between a type and the
// types it uses, and std_msgs/Header with builtin_interfaces/Time (which most types carry).

#define ROBOT_SEP "================================================================================\n"

#define ROBOT_HEADER_DEPS                                   \
  ROBOT_SEP "MSG: std_msgs/Header\n"                        \
            "builtin_interfaces/Time stamp\n"               \
            "string frame_id\n" ROBOT_SEP                   \
            "MSG: builtin_interfaces/Time\n"                \
            "int32 sec\n"                                   \
            "uint32 nanosec\n"
