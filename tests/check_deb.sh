#!/usr/bin/env bash
# The robotd Debian package (cpack, cmake/RobotPackage.cmake):
# 1. its control data: name, architecture, Depends (from dpkg-shlibdeps, with libc6, and iproute2),
#    the maintainer scripts (executable; the postinst creates the robotd user and enables the
#    units without starting them), /etc/robotd/robot.yaml a conffile;
# 2. its files (dpkg-deb -c): /usr/bin/robotd and robot, /etc/robotd/*.yaml, the units, the udev
#    rules, sysusers.d, the CAN bring-up script; nothing world-writable;
# 3. `systemd-analyze verify` on the units as packaged (where systemd-analyze exists);
# 4. with ROOT (a throw-away Debian root, e.g. `debootstrap --variant=minbase bookworm ROOT`) and a
#    package of the host's architecture: `apt-get install ./robotd_*.deb` inside it (dpkg --root
#    when apt cannot fetch the dependencies), then robotd --version, robot check-config on the
#    installed robot file, the robotd user, the units enabled. ROOT is changed: use a copy.
# Usage: check_deb.sh DEB [ROOT]
#        check_deb.sh --build BUILD_DIR [ROOT]   (cpack of BUILD_DIR into a temporary directory first)
set -uo pipefail
tmp="$(mktemp -d "${TMPDIR:-/tmp}/robotd-deb.XXXXXX")"
trap 'rm -rf "$tmp"' EXIT
if [ "${1:-}" = --build ]; then
  build="${2:?usage: check_deb.sh --build BUILD_DIR [ROOT]}"; shift 2
  (cd "$tmp" && cpack --config "$build/CPackConfig.cmake" -B "$tmp/pkg" >"$tmp/cpack.log" 2>&1) ||
    { cat "$tmp/cpack.log" >&2; echo "FAIL: cpack in $build" >&2; exit 1; }
  set -- "$(ls "$tmp"/pkg/robotd_*.deb)" "$@"
fi
deb="${1:?usage: check_deb.sh DEB [ROOT]}"
root="${2:-}"
fail=0
bad() { echo "FAIL: $*" >&2; fail=1; }
[ -f "$deb" ] || { echo "FAIL: no package $deb" >&2; exit 1; }

# 1. Control data.
field() { dpkg-deb -f "$deb" "$1"; }
[ "$(field Package)" = robotd ] || bad "Package is '$(field Package)', not robotd"
arch="$(field Architecture)"
case "$(basename "$deb")" in robotd_*_"$arch".deb) ;; *) bad "file name $(basename "$deb") does not end in _$arch.deb";; esac
depends="$(field Depends)"
echo "package: $(basename "$deb"), $(du -k "$deb" | cut -f1) KiB, Architecture: $arch"
echo "Depends: $depends"
for d in libc6 iproute2; do [[ "$depends" == *"$d"* ]] || bad "Depends lacks $d"; done
dpkg-deb -e "$deb" "$tmp/control" || bad "dpkg-deb -e failed"
for s in postinst prerm postrm; do
  [ -x "$tmp/control/$s" ] || bad "no executable $s"
  sh -n "$tmp/control/$s" 2>/dev/null || bad "$s is not valid sh"
done
grep -qx /etc/robotd/robot.yaml "$tmp/control/conffiles" 2>/dev/null || bad "/etc/robotd/robot.yaml is not a conffile"
grep -q 'useradd --system\|systemd-sysusers' "$tmp/control/postinst" || bad "the postinst creates no robotd user"
grep -q 'enable robotd-can.service robotd.service' "$tmp/control/postinst" || bad "the postinst does not enable the units"
! grep -qE 'systemctl (re)?start|deb-systemd-invoke (re)?start|--now' "$tmp/control/postinst" || bad "the postinst starts a service"

# 2. Files.
dpkg-deb -c "$deb" >"$tmp/contents" || bad "dpkg-deb -c failed"
for f in ./usr/bin/robotd ./usr/bin/robot ./etc/robotd/robot.yaml ./lib/systemd/system/robotd.service \
         ./lib/systemd/system/robotd-can.service ./lib/udev/rules.d/60-robotd.rules ./usr/lib/sysusers.d/robotd.conf \
         ./usr/libexec/robotd/can-up ./usr/share/robotd/config/sim.yaml ./usr/share/doc/robotd/README.md; do
  awk '{print $6}' "$tmp/contents" | grep -qx "$f" || bad "the package has no $f"
done
awk '{print $1, $6}' "$tmp/contents" | grep -E '^-rwx' | awk '{print $2}' | grep -qx ./usr/bin/robotd || bad "/usr/bin/robotd is not executable"
world="$(awk '$1 !~ /^l/ && substr($1, 9, 1) == "w" {print $6}' "$tmp/contents")"
[ -z "$world" ] || bad "world-writable in the package: $world"
echo "files: $(grep -c . "$tmp/contents") entries; $(awk '{print $6}' "$tmp/contents" | grep -E '^\./(usr/bin|etc|lib)/.' | grep -v '/$' | tr '\n' ' ')"

# 3. The units as packaged, through systemd's own parser (ExecStart pointed into the unpacked tree,
# which verify checks for an executable).
dpkg-deb -x "$deb" "$tmp/tree" || bad "dpkg-deb -x failed"
if command -v systemd-analyze >/dev/null; then
  mkdir -p "$tmp/verify"
  for u in robotd.service robotd-can.service; do
    sed -E "s#^(ExecStart=)(/[^ ]+)#\1$tmp/tree\2#" "$tmp/tree/lib/systemd/system/$u" >"$tmp/verify/$u"
  done
  out="$(cd "$tmp/verify" && systemd-analyze verify --man=no robotd.service robotd-can.service 2>&1)"; rc=$?
  if [ "$rc" -ne 0 ] || printf '%s\n' "$out" | grep -q 'robotd'; then bad "systemd-analyze verify: $out"; else
    echo "systemd-analyze verify robotd.service robotd-can.service: clean"; fi
else
  echo "systemd-analyze not installed: the units were not verified"
fi

# 4. Installed in a throw-away root.
if [ -n "$root" ]; then
  if [ "$arch" != "$(dpkg --print-architecture)" ]; then
    echo "root install skipped: the package is for $arch, this machine runs $(dpkg --print-architecture)"
  elif [ ! -x "$root/usr/bin/apt-get" ]; then
    bad "$root is not a Debian root (no usr/bin/apt-get)"
  else
    cp "$deb" "$root/tmp/$(basename "$deb")"
    cp /etc/resolv.conf "$root/etc/resolv.conf" 2>/dev/null || true
    log="$tmp/root-install.log"
    if chroot "$root" sh -c "apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends ./tmp/$(basename "$deb")" \
         >"$log" 2>&1 </dev/null; then
      echo "root: apt-get install ./$(basename "$deb") in $root"
    else
      tail -5 "$log" >&2
      bad "apt-get install of the package failed in $root"
    fi
    version="$(chroot "$root" /usr/bin/robotd --version 2>&1)" || bad "robotd --version in $root: $version"
    echo "root: robotd --version: $version"
    check="$(chroot "$root" /usr/bin/robot check-config /etc/robotd/robot.yaml 2>&1)" || bad "robot check-config /etc/robotd/robot.yaml in $root: $check"
    chroot "$root" getent passwd robotd >/dev/null || bad "no robotd user in $root"
    echo "root: user $(chroot "$root" id robotd 2>&1)"
    [ -L "$root/etc/systemd/system/multi-user.target.wants/robotd.service" ] || bad "robotd.service is not enabled in $root"
    [ -L "$root/etc/systemd/system/sys-subsystem-net-devices-can0.device.wants/robotd-can.service" ] ||
      bad "robotd-can.service is not enabled in $root"
    echo "root: enabled: $(cd "$root/etc/systemd/system" && ls -d ./*.wants/robotd* 2>/dev/null | tr '\n' ' ')"
  fi
fi

[ "$fail" -eq 0 ] && echo "package is complete"
exit "$fail"
