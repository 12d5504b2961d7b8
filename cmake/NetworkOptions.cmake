# Optional network servers of the live publication layer (app/bridge): auto-detected like the
# hardware libraries, cleanly off when absent (enabling one in a robot file then is a config error).
include(CheckIncludeFileCXX)

# The Foxglove WebSocket server: websocketpp over standalone Asio, JSON with nlohmann-json (all
# header-only Debian packages).
find_path(ROBOT_WEBSOCKETPP_INCLUDE websocketpp/server.hpp)
find_path(ROBOT_ASIO_INCLUDE asio.hpp)
find_path(ROBOT_NLOHMANN_INCLUDE nlohmann/json.hpp)
set(_found OFF)
if(ROBOT_WEBSOCKETPP_INCLUDE AND ROBOT_ASIO_INCLUDE AND ROBOT_NLOHMANN_INCLUDE)
  set(_found ON)
endif()
# As for the hardware options: a cached value that was the detection's follows a new detection.
if(DEFINED CACHE{ROBOT_WITH_FOXGLOVE} AND DEFINED CACHE{ROBOT_WITH_FOXGLOVE_AUTO} AND
   "${ROBOT_WITH_FOXGLOVE}" STREQUAL "${ROBOT_WITH_FOXGLOVE_AUTO}")
  set(ROBOT_WITH_FOXGLOVE ${_found} CACHE BOOL "Foxglove WebSocket live view" FORCE)
endif()
set(ROBOT_WITH_FOXGLOVE_AUTO ${_found} CACHE INTERNAL "what detection found for ROBOT_WITH_FOXGLOVE")
option(ROBOT_WITH_FOXGLOVE "Foxglove WebSocket live view (websocketpp, asio, nlohmann-json)" ${_found})
if(ROBOT_WITH_FOXGLOVE AND NOT _found)
  message(FATAL_ERROR "ROBOT_WITH_FOXGLOVE is ON but websocketpp, asio or nlohmann-json headers were not found")
endif()
list(APPEND ROBOT_HARDWARE_LIBS ROBOT_WITH_FOXGLOVE)
