robot_library(config
  SOURCES config_map.cpp robot_config.cpp world_config.cpp driver_config.cpp sim_error_config.cpp arm_model_yaml.cpp network_config.cpp sensor_driver_config.cpp
  DEPS robot::control robot::hal_sim robot::driver_canopen robot::driver_xsens robot::driver_gpio yaml-cpp)
