#!/usr/bin/env bash
# The installed tree agrees with itself: `cmake --install` into a throw-away DESTDIR, then the
# unit's ExecStart names an installed executable (and robot sits beside it), its --config names the
# installed robot file (which `robot check-config` accepts), the CAN device it binds to is the
# robot file's canopen.interface, its user comes from the installed sysusers.d file, the udev rules
# give that group the GPIO chips and set the FTDI latency timer (tests/check_udev_rules.sh checks
# the rest of them), robotd-can.service brings up the same interface with an installed script and
# the robot file's bit rate, and a reinstall keeps the robot's own /etc file. Done for the
# configured prefix and for `--prefix /opt/robotd`.
# Usage: check_install.sh BUILD_DIR [CMAKE]
set -euo pipefail
build="${1:?usage: check_install.sh BUILD_DIR [CMAKE]}"
cmake="${2:-cmake}"
tmp="$(mktemp -d "${TMPDIR:-/tmp}/robotd-install.XXXXXX")"
trap 'rm -rf "$tmp"' EXIT
fail=0
bad() { echo "FAIL: $*" >&2; fail=1; }

prefix="$(sed -n 's/^CMAKE_INSTALL_PREFIX:PATH=//p' "$build/CMakeCache.txt")"
[ -n "$prefix" ] || { echo "no CMAKE_INSTALL_PREFIX in $build/CMakeCache.txt" >&2; exit 1; }

# check_tree ROOT PREFIX: the checks on one installed tree.
check_tree() {
  local root="$1" pfx="$2"
  local units; units="$(find "$root" -path '*/systemd/system/robotd.service')"
  [ "$(printf '%s\n' "$units" | grep -c .)" -eq 1 ] || { bad "[$pfx] want one installed robotd.service, found: '$units'"; return; }
  local unit="$units"
  echo "[$pfx] unit: ${unit#"$root"}"
  local unit_dir="$pfx/lib/systemd/system"
  [ "$pfx" = /usr ] && unit_dir=/lib/systemd/system  # Debian 12's systemdsystemunitdir
  [ "${unit#"$root"}" = "$unit_dir/robotd.service" ] || echo "  (unit directory overridden: ${unit#"$root"})"

  local exec; exec="$(sed -n 's/^ExecStart=//p' "$unit")"
  [ "$(printf '%s\n' "$exec" | grep -c .)" -eq 1 ] || { bad "[$pfx] want one ExecStart=, got '$exec'"; return; }
  local bin; bin="$(printf '%s\n' "$exec" | awk '{print $1}' | sed 's/^[-@:+!]*//')"
  case "$bin" in /*) ;; *) bad "[$pfx] ExecStart binary '$bin' is not an absolute path";; esac
  [ "$bin" = "$pfx/bin/robotd" ] || bad "[$pfx] ExecStart runs $bin, the prefix's binary is $pfx/bin/robotd"
  { [ -f "$root$bin" ] && [ -x "$root$bin" ]; } || bad "[$pfx] ExecStart's $bin is not an installed executable"
  local robot_bin; robot_bin="$(dirname "$bin")/robot"
  { [ -f "$root$robot_bin" ] && [ -x "$root$robot_bin" ]; } || bad "[$pfx] $robot_bin is not an installed executable"

  local config; config="$(printf '%s\n' "$exec" | sed -n 's/.*--config[= ]\([^ ]*\).*/\1/p')"
  [ -n "$config" ] || { bad "[$pfx] ExecStart has no --config FILE: $exec"; return; }
  [ -f "$root$config" ] || { bad "[$pfx] the unit's robot file $config is not installed"; return; }
  echo "[$pfx] runs: $bin --config $config"
  if [ -x "$root$robot_bin" ]; then
    local check; check="$("$root$robot_bin" check-config "$root$config" 2>&1)" ||
      bad "[$pfx] robot check-config rejects the installed $config: $check"
  fi

  # The CAN device the unit waits for is the one the robot file drives.
  local iface; iface="$(awk '/^canopen:/{f=1; next} /^[^ #]/{f=0} f && $1=="interface:"{print $2; exit}' "$root$config")"
  local binds; binds="$(sed -n 's/^BindsTo=sys-subsystem-net-devices-\(.*\)\.device$/\1/p' "$unit")"
  [ -n "$binds" ] || bad "[$pfx] the unit does not bind to a CAN network device"
  grep -qx "After=sys-subsystem-net-devices-$binds.device" "$unit" || bad "[$pfx] no After= for the device it binds to"
  [ "$binds" = "$iface" ] || bad "[$pfx] the unit binds to '$binds', the robot file's canopen.interface is '$iface'"

  # The user and group the unit runs as come from the installed sysusers.d file.
  local user group; user="$(sed -n 's/^User=//p' "$unit")"; group="$(sed -n 's/^Group=//p' "$unit")"
  local sysusers; sysusers="$(find "$root" -path '*/sysusers.d/robotd.conf' | head -1)"
  [ -n "$sysusers" ] || bad "[$pfx] no sysusers.d/robotd.conf"
  [ -z "$sysusers" ] || grep -qE "^u $user " "$sysusers" || bad "[$pfx] sysusers.d/robotd.conf does not create the unit's user '$user'"

  local rules; rules="$(find "$root" -path '*/udev/rules.d/60-robotd.rules' | head -1)"
  if [ -z "$rules" ]; then
    bad "[$pfx] no udev rules installed"
  else
    echo "[$pfx] udev: ${rules#"$root"}"
    grep -qE "^SUBSYSTEM==\"gpio\", KERNEL==\"gpiochip\*\", GROUP=\"$group\", MODE=\"0660\"" "$rules" ||
      bad "[$pfx] the udev rules do not give group '$group' the GPIO chips"
    grep -qE '^ACTION=="add", SUBSYSTEM=="usb-serial", DRIVER=="ftdi_sio", ATTR\{latency_timer\}="1"' "$rules" ||
      bad "[$pfx] the udev rules do not set the FTDI latency timer"
  fi

  # The CAN bring-up: the same interface, before robotd, with an installed script and the robot file.
  local can_unit; can_unit="$(dirname "$unit")/robotd-can.service"
  if [ ! -f "$can_unit" ]; then
    bad "[$pfx] no robotd-can.service beside robotd.service"
  else
    grep -qx "BindsTo=sys-subsystem-net-devices-$binds.device" "$can_unit" || bad "[$pfx] robotd-can.service binds to another device than robotd.service"
    grep -qx "Before=robotd.service" "$can_unit" || bad "[$pfx] robotd-can.service is not ordered before robotd.service"
    grep -qx "After=robotd-can.service" "$unit" || bad "[$pfx] robotd.service is not ordered after robotd-can.service"
    local can_exec; can_exec="$(sed -n 's/^ExecStart=//p' "$can_unit")"
    local can_up; can_up="$(printf '%s\n' "$can_exec" | awk '{print $1}')"
    { [ -f "$root$can_up" ] && [ -x "$root$can_up" ]; } || bad "[$pfx] robotd-can.service's $can_up is not an installed executable"
    [ "$(printf '%s\n' "$can_exec" | awk '{print $2, $3}')" = "$binds $config" ] ||
      bad "[$pfx] robotd-can.service runs '$can_exec', not for $binds and $config"
    grep -qE '^  bitrate_bps: [0-9]+' "$root$config" || bad "[$pfx] the installed robot file has no canopen.bitrate_bps"
    local network; network="$(find "$root" -name "80-robotd-$binds.network" | head -1)"
    { [ -n "$network" ] && grep -qx "Name=$binds" "$network" &&
      grep -qx "BitRate=$(awk '$1=="bitrate_bps:"{print $2; exit}' "$root$config")" "$network"; } ||
      bad "[$pfx] no systemd-networkd file for $binds at the robot file's bit rate"
  fi

  local doc; doc="$(sed -n 's|^Documentation=file://||p' "$unit")"
  [ -z "$doc" ] || [ -f "$root$doc" ] || bad "[$pfx] Documentation= names $doc, which is not installed"
  [ -d "$root$pfx/share/robotd/scenarios" ] && [ -f "$root$pfx/share/robotd/config/sim.yaml" ] ||
    bad "[$pfx] share/robotd/{config,scenarios} missing"

  # systemd's own parser, where there is one: on a copy whose ExecStart points into the tree
  # (verify checks that the binary exists). Only warnings about this unit count.
  if command -v systemd-analyze >/dev/null; then
    mkdir -p "$root.verify"
    sed "s|^ExecStart=$bin|ExecStart=$root$bin|" "$unit" >"$root.verify/robotd.service"
    [ ! -f "$can_unit" ] || sed -E "s#^ExecStart=(/[^ ]+)#ExecStart=$root\1#" "$can_unit" >"$root.verify/robotd-can.service"
    local out rc=0; out="$(cd "$root.verify" && systemd-analyze verify --man=no ./*.service 2>&1)" || rc=$?
    if [ "$rc" -ne 0 ] || printf '%s\n' "$out" | grep -q 'robotd'; then bad "[$pfx] systemd-analyze verify: $out"; fi
  fi
}

install_into() {  # install_into ROOT [cmake --install options]
  local root="$1"; shift
  DESTDIR="$root" "$cmake" --install "$build" "$@" >"$tmp/install.log" 2>&1 || { cat "$tmp/install.log" >&2; return 1; }
}

# 1. The configured prefix.
root="$tmp/root"
install_into "$root" || { echo "FAIL: cmake --install $build" >&2; exit 1; }
[ -z "$(find "$tmp/root" -path '*/usr/local/*' -print -quit)" ] || [ "$prefix" = /usr/local ] ||
  bad "files installed under /usr/local although the prefix is $prefix"
check_tree "$root" "$prefix"
config="$(sed -n 's/^ExecStart=.*--config[= ]\([^ ]*\).*/\1/p' "$(find "$root" -path '*/systemd/system/robotd.service')")"
# A reinstall leaves the robot's own file alone.
if [ -n "$config" ] && [ -f "$root$config" ]; then
  echo "# the robot's own edit" >>"$root$config"
  install_into "$root" || bad "reinstall failed"
  grep -q "the robot's own edit" "$root$config" || bad "a reinstall overwrote $config"
fi

# 2. Another prefix given at install time: the unit follows it.
install_into "$tmp/opt" --prefix /opt/robotd || bad "cmake --install --prefix /opt/robotd failed"
check_tree "$tmp/opt" /opt/robotd
opt_config="$(sed -n 's/^ExecStart=.*--config[= ]\([^ ]*\).*/\1/p' "$tmp/opt/opt/robotd/lib/systemd/system/robotd.service" 2>/dev/null || true)"
case "$opt_config" in
  /etc/opt/robotd/*) ;;  # GNUInstallDirs' SYSCONFDIR for a prefix /opt/NAME
  *) bad "prefix /opt/robotd: the robot file is '$opt_config', not under /etc/opt/robotd/";;
esac

[ "$fail" -eq 0 ] && echo "installed tree is consistent"
exit "$fail"
