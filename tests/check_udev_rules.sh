#!/usr/bin/env bash
# The udev rules robotd installs (app/udev/60-robotd.rules), checked without devices:
# - every rule parses: comma-separated KEY[{attr}] OP "value" with udev's keys and operators,
#   at least one match and one assignment; `udevadm verify` too where udev has it (systemd >= 253);
# - nothing world-writable, and every group one the service has (robotd, dialout, video);
# - the devices of the robot are covered: Mesa USB 0852:*, Xsens 2639:* and FTDI 0403:d388-d38f
#   (each product ID matched by a glob of the rules, as udev's fnmatch matches it), the FTDI
#   latency timer at 1 ms, GPIO chips, video devices (FireWire IIDC cameras: when their rule is there).
# Usage: check_udev_rules.sh RULES_FILE
set -uo pipefail
rules="${1:?usage: check_udev_rules.sh RULES_FILE}"
fail=0
bad() { echo "FAIL: $*" >&2; fail=1; }

match_keys='ACTION|DEVPATH|KERNEL|KERNELS|NAME|SYMLINK|SUBSYSTEM|SUBSYSTEMS|DRIVER|DRIVERS|ATTR|ATTRS|SYSCTL|ENV|CONST|TAG|TAGS|TEST|PROGRAM|RESULT'
assign_keys='NAME|SYMLINK|OWNER|GROUP|MODE|SECLABEL|ATTR|SYSCTL|ENV|TAG|RUN|LABEL|GOTO|IMPORT|OPTIONS'
groups_ok='robotd dialout video'

declare -a lines=()
n=0 cont=""
while IFS= read -r raw || [ -n "$raw" ]; do
  n=$((n + 1))
  line="$cont$raw"
  if [[ "$line" == *\\ ]]; then cont="${line%\\}"; continue; fi
  cont=""
  [[ "$line" =~ ^[[:space:]]*(#|$) ]] && continue
  lines+=("$n:$line")
done <"$rules"
[ ${#lines[@]} -gt 0 ] || bad "$rules has no rules"

all=""
for entry in "${lines[@]}"; do
  ln="${entry%%:*}" rule="${entry#*:}"
  matches=0 assigns=0 rest="$rule"
  while [ -n "$rest" ]; do
    rest="${rest#"${rest%%[![:space:]]*}"}"
    if [[ "$rest" =~ ^([A-Z_]+)(\{[^}]+\})?(==|!=|\+=|-=|:=|=)\"([^\"]*)\"[[:space:]]*(,|$)(.*)$ ]]; then
      key="${BASH_REMATCH[1]}" op="${BASH_REMATCH[3]}" value="${BASH_REMATCH[4]}" rest="${BASH_REMATCH[6]}"
      if [ "$op" = "==" ] || [ "$op" = "!=" ]; then
        [[ "$key" =~ ^($match_keys)$ ]] || bad "line $ln: '$key' is not a udev match key"
        matches=$((matches + 1))
      else
        [[ "$key" =~ ^($assign_keys)$ ]] || bad "line $ln: '$key' cannot be assigned"
        assigns=$((assigns + 1))
        case "$key" in
          MODE)
            [[ "$value" =~ ^0?[0-7]{3}$ ]] || bad "line $ln: MODE '$value' is not an octal mode"
            (( (8#$value & 8#002) == 0 )) || bad "line $ln: MODE $value is world-writable"
            (( (8#$value & 8#007) == 0 )) || bad "line $ln: MODE $value gives others access" ;;
          GROUP)
            [[ " $groups_ok " == *" $value "* ]] || bad "line $ln: GROUP '$value' is none the service has ($groups_ok)" ;;
          OWNER) bad "line $ln: OWNER= (robotd gets access through its groups)" ;;
        esac
      fi
    else
      bad "line $ln: cannot parse '$rest'"
      break
    fi
  done
  [ "$matches" -gt 0 ] || bad "line $ln: no match key (the rule would apply to every device)"
  [ "$assigns" -gt 0 ] || bad "line $ln: assigns nothing"
  all+="$rule"$'\n'
done

# The devices. has RULE-FRAGMENT...: some rule holds every fragment.
has() {
  local r f ok
  while IFS= read -r r; do
    ok=1
    for f in "$@"; do [[ "$r" == *"$f"* ]] || { ok=0; break; }; done
    [ "$ok" -eq 1 ] && return 0
  done <<<"$all"
  return 1
}
has 'ATTR{idVendor}=="0852"' 'GROUP="robotd"' || bad "no rule for the Mesa SR3000 (USB 0852:*)"
has 'ATTR{idVendor}=="2639"' 'GROUP="robotd"' || bad "no rule for the Xsens USB device (2639:*)"
has 'ATTRS{idVendor}=="2639"' 'SUBSYSTEM=="tty"' 'GROUP="robotd"' || bad "no rule for the Xsens tty (2639:*)"
has 'SUBSYSTEM=="gpio"' 'KERNEL=="gpiochip*"' 'GROUP="robotd"' || bad "no rule for the GPIO chips"
has 'SUBSYSTEM=="video4linux"' 'MODE="0660"' || bad "no rule for the video devices"
# FireWire IIDC cameras: drivers/dc1394's rule (its own change); when there, group robotd.
if has 'SUBSYSTEM=="firewire"'; then
  has 'SUBSYSTEM=="firewire"' '0x00a02d' 'GROUP="robotd"' || bad "the FireWire rule is not for IIDC cameras (0x00a02d) and group robotd"
else
  echo "no FireWire rule yet (drivers/dc1394 adds it)"
fi
has 'DRIVER=="ftdi_sio"' 'ATTR{latency_timer}="1"' || bad "the FTDI latency timer is not set to 1 ms"
# Each Xsens FTDI product ID d388..d38f, through the globs of the tty rules for vendor 0403.
globs="$(grep -o 'ATTRS{idVendor}=="0403", ATTRS{idProduct}=="[^"]*"' <<<"$all" | sed 's/.*idProduct}=="\(.*\)"/\1/')"
for pid in d388 d389 d38a d38b d38c d38d d38e d38f; do
  hit=0
  while IFS= read -r g; do
    # shellcheck disable=SC2254
    [ -n "$g" ] && case "$pid" in $g) hit=1 ;; esac
  done <<<"$globs"
  [ "$hit" -eq 1 ] || bad "no rule gives the Xsens FTDI device 0403:$pid to group robotd"
done
for pid in d387 d390 6001; do
  while IFS= read -r g; do
    # shellcheck disable=SC2254
    [ -n "$g" ] && case "$pid" in $g) bad "the Xsens FTDI rule also matches 0403:$pid" ;; esac
  done <<<"$globs"
done

# udev's own parser, where it has one.
if command -v udevadm >/dev/null && udevadm verify --help >/dev/null 2>&1; then
  udevadm verify --resolve-names=never "$rules" || bad "udevadm verify rejects $rules"
else
  echo "udevadm verify not available here (udev of systemd >= 253): the rules were parsed by this script only"
fi

[ "$fail" -eq 0 ] && echo "udev rules: ${#lines[@]} rules, parsed, nothing world-writable, the robot's devices covered"
exit "$fail"
