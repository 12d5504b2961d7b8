#!/usr/bin/env bash
# DESIGN.md section 1: arrows only point down. Fails on any include that points up.
set -euo pipefail
root="${1:-$(cd "$(dirname "$0")/.." && pwd)}"
cd "$root"
fail=0
check() {  # check DIR FORBIDDEN_PREFIX...
  local dir="$1"; shift
  [ -d "$dir" ] || return 0
  for bad in "$@"; do
    if grep -rnE "#include \"${bad}" "$dir" --include='*.hpp' --include='*.cpp' | grep -v "/test/"; then
      echo "dependency rule: $dir must not include $bad" >&2
      fail=1
    fi
  done
}
check drivers/hal   "app/" "estimation/" "control/" "hal_sim/" "drivers/[a-gi-z]" "drivers/h[b-z]"
check estimation    "app/" "drivers/[a-gi-z]" "drivers/h[b-z]" "hal_sim/" "control/"
check control       "app/" "drivers/[a-gi-z]" "drivers/h[b-z]" "hal_sim/" "estimation/"
check hal_sim       "app/" "control/"
for d in drivers/*/; do
  d="${d%/}"
  case "$d" in drivers/hal|drivers/serial|drivers/socketcan) continue;; esac
  check "$d" "app/" "estimation/" "control/" "hal_sim/"
done
[ "$fail" -eq 0 ] && echo "dependency rule holds"
exit "$fail"
