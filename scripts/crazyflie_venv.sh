#!/usr/bin/env bash
# Creates the crazyflie_bridge's Python environment in a build directory:
#   <out>/venv   venv of Debian's /usr/bin/python3 (python3-venv), --system-site-packages (Debian's
#                rospy and numpy stay visible), with exactly the pinned crazyflie/requirements.txt
#                (Bitcraze's cflib and the USB packages it imports) from PyPI, --no-deps.
# Usage: scripts/crazyflie_venv.sh <out-dir>. Re-running is cheap: the venv is rebuilt only when
# requirements.txt changes. Prints <out-dir>.
set -euo pipefail
src="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:?usage: crazyflie_venv.sh <out-dir>}"
mkdir -p "$out"
out="$(cd "$out" && pwd)"
req="$src/crazyflie/requirements.txt"
py=/usr/bin/python3

stamp="$(sha256sum "$req" | cut -d' ' -f1)"
if [ ! -x "$out/venv/bin/python" ] || [ "$(cat "$out/venv/.stamp" 2>/dev/null)" != "$stamp" ]; then
  rm -rf "$out/venv"
  if ! "$py" -m venv --system-site-packages "$out/venv"; then
    echo "crazyflie_venv.sh: '$py -m venv' failed: install python3-venv (scripts/install_deps.sh)" >&2
    exit 1
  fi
  "$out/venv/bin/python" -m pip install --disable-pip-version-check --no-input -q --no-deps -r "$req"
  # The import the bridge needs, with Debian's numpy (fails here, at configure time, not in flight).
  "$out/venv/bin/python" -c 'import cflib.crtp, cflib.crazyflie, rospy' 
  echo "$stamp" > "$out/venv/.stamp"
fi
echo "$out"
