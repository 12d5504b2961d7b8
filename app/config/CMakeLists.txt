robot_library(config
  SOURCES config_map.cpp robot_config.cpp world_config.cpp
  DEPS robot::control robot::hal_sim yaml-cpp)
