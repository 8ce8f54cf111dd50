#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: installs what is missing, builds, and runs the
# default simulated scenario headless, printing what happened and writing plots to output/.
#   sudo bash scripts/run_demo.sh            (SCENARIO=<name> to pick another, see README)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/build.sh
set +u; source install/setup.bash; set -u
mkdir -p output
job_start=$(date +%s)
echo "[aerial_phri] vehicle descriptions (aerial_phri_info):"
for v in urdf/*.urdf; do
  name=$(basename "$v" .urdf)
  rosrun aerial_phri aerial_phri_info "$v" > "output/${name}_info.yaml"
  /usr/bin/python3 - "$name" "output/${name}_info.yaml" <<'PY'
import sys, yaml
name, path = sys.argv[1], sys.argv[2]
d = yaml.safe_load(open(path))
env = d["envelope"]
print("  %-18s n=%d mass=%.3f kg rank=%d fully_actuated=%s cond(J)=%.1f hover=%s rad/s"
      % (name, d["n"], d["mass"], d["rank"], d["fully_actuated"], d["condition"],
         ",".join("%.0f" % w for w in d["hover_speeds"])))
print("  %-18s lateral force at hover: fx [%.2f, %.2f] N, fy [%.2f, %.2f] N" %
      ("", env["fx"]["min"], env["fx"]["max"], env["fy"]["min"], env["fy"]["max"]))
PY
done
# The interaction story ("Feel and yield"): the same scripted person pushes and twists the tilted
# hexarotor twice, once stiff (the admittance passes the nominal reference through) and once
# compliant (it yields like the mass-spring-damper of config/hexarotor_tilted_admittance.yaml).
# The momentum observer estimates the wrench (controller and observer models 10 % light); the
# summary prints, per push, the estimated vs the true wrench and the displacement vs F/K.
# SCENARIO=<launch name> runs another scenario instead (e.g. hover_and_reorient, crazyflie).
if [ -n "${SCENARIO:-}" ]; then
  bash scripts/run_scenario.sh "$SCENARIO"
else
  estimate_args=(observer:=momentum)
  if [ ! -e install/aerial_phri/lib/libaerial_phri_estimation_nodelets.so ]; then
    echo "[aerial_phri] no wrench observer built: the admittance reads the simulator's true wrench"
    estimate_args=(observer:=none estimate_topic:=wrench/true)
  fi
  for compliant in false true; do
    mode=$([ "$compliant" = true ] && echo compliant || echo stiff)
    RUN_TAG="push_interaction_${mode}" bash scripts/run_scenario.sh push_interaction \
      compliant:="$compliant" "${estimate_args[@]}"
  done
fi
# Each run is recorded by the C++ lockstep_recorder at full lockstep speed; the report reads the
# bag and writes the plots (scripts/plot_run draws any bag again).
echo "[aerial_phri] main job took $(( $(date +%s) - job_start )) s wall after the build; outputs in $(pwd)/output"
