# Loading a recording for replay needs only the MCAP reader; running it needs the daemon's loops.
robot_library(replay_log SOURCES replay_log.cpp replay_recording.cpp replay_devices.cpp recording_diff.cpp DEPS robot::recording robot::hal Eigen3::Eigen)
robot_library(replay
  SOURCES replay_run.cpp
  DEPS robot::replay_log robot::recording robot::robotd_core)
