robot_library(replay
  SOURCES replay_log.cpp replay_run.cpp
  DEPS robot::recording robot::robotd_core)
