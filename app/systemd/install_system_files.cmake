# Install-time part of robotd's installation (included by app/CMakeLists.txt's install(CODE)):
# the files that name other installed files - robotd.service (ExecStart, --config) and the robot
# file /etc/robotd/robot.yaml - are written from the prefix this install uses, so
# `cmake --install build --prefix /opt/robotd` gets a unit that runs /opt/robotd/bin/robotd as
# surely as the configured prefix does.
#
# In: CMAKE_INSTALL_PREFIX (set by cmake_install.cmake), ROBOT_UNIT_TEMPLATE, ROBOT_HIL_YAML,
# ROBOT_WORK_DIR, ROBOT_BINDIR, ROBOT_SYSCONFDIR, ROBOT_DATADIR, ROBOT_DOCDIR, ROBOT_UNIT_DIR,
# ROBOT_UDEV_RULES_DIR, ROBOT_SYSUSERS_DIR (as configured: relative ones are under the prefix),
# ROBOT_CAN_INTERFACE, ROBOT_SYSTEMD_SOURCE_DIR (robotd-can.service.in, robotd-can-up,
# robotd-can.network.in), ROBOT_UDEV_RULES, ROBOT_LIBEXECDIR.

# GNUInstallDirs' rule for a relative directory, with its special case for SYSCONFDIR: /etc for
# the prefixes / and /usr, /etc/opt/NAME for /opt/NAME.
function(robot_full_dir out dir)
  if(IS_ABSOLUTE "${dir}")
    set(full "${dir}")
  elseif(dir STREQUAL "etc" AND CMAKE_INSTALL_PREFIX MATCHES "^/(usr/?)?$")
    set(full "/etc")
  elseif(dir STREQUAL "etc" AND CMAKE_INSTALL_PREFIX MATCHES "^/opt/(.*)")
    set(full "/etc/opt/${CMAKE_MATCH_1}")
  elseif(dir MATCHES "^lib/(systemd/system|udev/rules.d)$" AND CMAKE_INSTALL_PREFIX MATCHES "^/(usr/?)?$")
    set(full "/${dir}")  # Debian 12's systemdsystemunitdir and udevdir: /lib/... (also under merged /usr)
  else()
    set(full "${CMAKE_INSTALL_PREFIX}/${dir}")
  endif()
  string(REGEX REPLACE "/+$" "" full "${full}")
  string(REGEX REPLACE "//+" "/" full "${full}")
  set(${out} "${full}" PARENT_SCOPE)
endfunction()

robot_full_dir(CMAKE_INSTALL_FULL_BINDIR "${ROBOT_BINDIR}")
robot_full_dir(CMAKE_INSTALL_FULL_DATADIR "${ROBOT_DATADIR}")
robot_full_dir(CMAKE_INSTALL_FULL_DOCDIR "${ROBOT_DOCDIR}")
robot_full_dir(_sysconfdir "${ROBOT_SYSCONFDIR}")
robot_full_dir(ROBOT_SYSTEMD_UNIT_DIR "${ROBOT_UNIT_DIR}")
robot_full_dir(ROBOT_UDEV_RULES_DIR "${ROBOT_UDEV_RULES_DIR}")
robot_full_dir(ROBOT_SYSUSERS_DIR "${ROBOT_SYSUSERS_DIR}")
robot_full_dir(_libexecdir "${ROBOT_LIBEXECDIR}")
set(ROBOT_LIBEXEC_DIR "${_libexecdir}/robotd")
set(ROBOT_CONFIG_DIR "${_sysconfdir}/robotd")

# The units: robotd and the CAN bring-up it is ordered after, with its script.
configure_file("${ROBOT_UNIT_TEMPLATE}" "${ROBOT_WORK_DIR}/robotd.service" @ONLY)
configure_file("${ROBOT_SYSTEMD_SOURCE_DIR}/robotd-can.service.in" "${ROBOT_WORK_DIR}/robotd-can.service" @ONLY)
file(INSTALL DESTINATION "${ROBOT_SYSTEMD_UNIT_DIR}" TYPE FILE
  FILES "${ROBOT_WORK_DIR}/robotd.service" "${ROBOT_WORK_DIR}/robotd-can.service")
file(INSTALL DESTINATION "${ROBOT_LIBEXEC_DIR}" TYPE PROGRAM RENAME can-up FILES "${ROBOT_SYSTEMD_SOURCE_DIR}/robotd-can-up")
file(INSTALL DESTINATION "${ROBOT_UDEV_RULES_DIR}" TYPE FILE FILES "${ROBOT_UDEV_RULES}")

# The robot file the unit runs: hil.yaml's robot with hil.enabled: false, so robotd's real drivers
# open the CAN interface, serial port and GPIO chip it names. A fresh copy goes to
# share/robotd/config/robot.yaml every time; /etc/robotd/robot.yaml only when there is none, so an
# install never overwrites the robot's own file.
file(READ "${ROBOT_HIL_YAML}" _hil)
string(REGEX REPLACE "^(#[^\n]*\n)+" "" _body "${_hil}")  # the HIL header comment
string(REGEX REPLACE "\nhil:\n  enabled: true[^\n]*"
  "\nhil:\n  enabled: false            # the real CAN interface, serial port and GPIO chip below are opened"
  _robot "${_body}")
if(_robot STREQUAL _body)
  message(FATAL_ERROR "${ROBOT_HIL_YAML} has no 'hil:' / '  enabled: true' lines to make the installed hardware robot file from")
endif()
# The CAN interface the unit binds to (ROBOT_CAN_INTERFACE) is the one the robot file drives.
if(NOT _robot MATCHES "
canopen:
  interface: [^ 
]+")
  message(FATAL_ERROR "${ROBOT_HIL_YAML} has no 'canopen:' / '  interface:' lines")
endif()
string(REGEX REPLACE "
canopen:
  interface: [^ 
]+" "
canopen:
  interface: ${ROBOT_CAN_INTERFACE}" _robot "${_robot}")
# The systemd-networkd alternative to robotd-can.service, at the robot file's bit rate.
if(_robot MATCHES "\ncanopen:\n(  [^\n]*\n)*  bitrate_bps: ([0-9]+)")
  set(ROBOT_CAN_BITRATE "${CMAKE_MATCH_2}")
else()
  message(FATAL_ERROR "${ROBOT_HIL_YAML} has no canopen: bitrate_bps line")
endif()
configure_file("${ROBOT_SYSTEMD_SOURCE_DIR}/robotd-can.network.in"
  "${ROBOT_WORK_DIR}/80-robotd-${ROBOT_CAN_INTERFACE}.network" @ONLY)
file(INSTALL DESTINATION "${CMAKE_INSTALL_FULL_DATADIR}/robotd/network" TYPE FILE
  FILES "${ROBOT_WORK_DIR}/80-robotd-${ROBOT_CAN_INTERFACE}.network")
file(WRITE "${ROBOT_WORK_DIR}/robot.yaml"
"# The robot file robotd.service runs (${ROBOT_CONFIG_DIR}/robot.yaml): app/config/hil.yaml with
# hil.enabled: false, i.e. robotd's real drivers on the devices named below. Adapt it to the robot
# and check it with `robot check-config ${ROBOT_CONFIG_DIR}/robot.yaml`. A new install leaves this
# file alone and puts a fresh copy in ${CMAKE_INSTALL_FULL_DATADIR}/robotd/config/robot.yaml.
${_robot}")
file(INSTALL DESTINATION "${CMAKE_INSTALL_FULL_DATADIR}/robotd/config" TYPE FILE FILES "${ROBOT_WORK_DIR}/robot.yaml")
# file(INSTALL) puts DESTDIR in front of the destination itself; the existence check must too.
if(EXISTS "$ENV{DESTDIR}${ROBOT_CONFIG_DIR}/robot.yaml")
  message(STATUS "Keeping: $ENV{DESTDIR}${ROBOT_CONFIG_DIR}/robot.yaml (a fresh example is in "
                 "${CMAKE_INSTALL_FULL_DATADIR}/robotd/config/robot.yaml)")
else()
  file(INSTALL DESTINATION "${ROBOT_CONFIG_DIR}" TYPE FILE FILES "${ROBOT_WORK_DIR}/robot.yaml")
endif()
