#!/usr/bin/env bash
# The demo from nothing: installs what is missing, builds, then starts
# sim_node, uav_node and usv_node as three processes talking over Fast DDS on
# loopback (and a recorder of the mission's topics), shows a live line while
# the USV sails to the scenario's goal, stops everything cleanly at the goal
# or on timeout, and writes a report: map.png, states.png, metrics.md, the
# record (CSV) and each node's log. It prints the mission's outcome, from the
# record (make_report: collided, arrived, aborted (<reason>) or timed out).
# Usage (as root on Debian 12):
#   bash scripts/run_demo.sh [--scenario NAME] [--fast] [--otter-bridge] [--px4-bridge] [--report DIR] [--timeout S]
#     --scenario NAME  a file of config/scenarios/ (default: paper)
#     --fast           lockstep: the nodes run on the simulator's clock, as fast as they can
#     --otter-bridge   the vessel through otter_bridge and sim_node's emulation of the Otter's
#                      own TCP interface, as on the real vessel (real time only)
#     --px4-bridge     the UAV through px4_bridge and sim_node's emulation of PX4's own DDS
#                      topics, as on the real drone (real time only); with --otter-bridge
#                      both vehicles speak their own interfaces
#     --report DIR     where the report goes (default: report/demo)
#     --timeout S      give up after S seconds of wall time (default: 120)
# Environment: TANDEM_DOMAIN_ID (default 0).
# Exit code: 0 arrived (every node exited cleanly and the report was written);
# 3 collided; 4 aborted; 5 timed out; 1 arrived but a node did not exit
# cleanly, or no report; 2 a bad option or scenario.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
root=$(pwd)
scenario=paper
fast=0
otter=0
px4=0
report=$root/report/demo
timeout_s=120
while [ $# -gt 0 ]; do
  case "$1" in
    --scenario) scenario=$2; shift 2 ;;
    --fast) fast=1; shift ;;
    --otter-bridge) otter=1; shift ;;
    --px4-bridge) px4=1; shift ;;
    --report) report=$(realpath -m "$2"); shift 2 ;;
    --timeout) timeout_s=$2; shift 2 ;;
    [0-9]*) timeout_s=$1; shift ;;
    *) echo "unknown option $1 (see the usage at the top of $0)" >&2; exit 2 ;;
  esac
done
scenario_file=$root/config/scenarios/$scenario.yaml
[ -f "$scenario_file" ] || { echo "no scenario $scenario_file" >&2; exit 2; }
[ "$fast" = 1 ] && [ "$otter" = 1 ] && { echo "--otter-bridge runs in real time only (the Otter's interface has no lockstep)" >&2; exit 2; }
[ "$fast" = 1 ] && [ "$px4" = 1 ] && { echo "--px4-bridge runs in real time only (PX4's clock has no lockstep)" >&2; exit 2; }

bash scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build -j2 --target sim_node uav_node usv_node recorder make_report otter_bridge px4_bridge

domain=${TANDEM_DOMAIN_ID:-0}
mkdir -p "$report"
rm -rf "$report"/*.log "$report/record" "$report/config" "$report/models"
# The nodes' configuration, adjusted for this run, beside the report.
cp -r config "$report/config"
ln -s "$root/models" "$report/models"
if [ "$otter" = 1 ]; then
  # sim_node serves the Otter's interface on an ephemeral port on 127.0.0.1 and
  # publishes no vessel state of its own: otter_bridge does, from the telemetry.
  sed -i -z 's/otter_emulator:[^\n]*\n  enabled: false/otter_emulator:\n  enabled: true/; s/\n  port: 2009 /\n  port: 0 /' "$report/config/sim_node.yaml"
fi
if [ "$px4" = 1 ]; then
  # sim_node serves PX4's DDS topics and publishes no UAV state of its own:
  # px4_bridge does, from PX4's odometry.
  sed -i -z 's/px4_emulator:\([^\n]*\)\n  enabled: false/px4_emulator:\1\n  enabled: true/' "$report/config/sim_node.yaml"
fi
if [ "$fast" = 1 ]; then
  sed -i 's/^  mode: realtime/  mode: lockstep/' "$report/config/sim_node.yaml"
  sed -i 's/^time_source: wall/time_source: sim/' "$report/config/usv_node.yaml" "$report/config/uav_node.yaml"
fi
shm_before=$(ls /dev/shm | grep -c fastrtps || true)

declare -A pids
start_node() {  # name, binary, extra arguments
  local name=$1 binary=$2
  shift 2
  "$binary" --config "$report/config/$name.yaml" --domain "$domain" "$@" >"$report/$name.log" 2>&1 &
  pids[$name]=$!
}
stop_all() {
  for n in "${!pids[@]}"; do kill -INT "${pids[$n]}" 2>/dev/null || true; done
  for n in "${!pids[@]}"; do wait "${pids[$n]}" 2>/dev/null || true; done
  [ -n "${recorder_pid:-}" ] && kill -INT "$recorder_pid" 2>/dev/null || true
}
trap stop_all EXIT

echo "== Tandem demo: scenario '$scenario'$([ "$fast" = 1 ] && echo ", lockstep (faster than real time)") on DDS domain $domain (loopback + shared memory only)"
echo "   report in $report"
build/tools/recorder --out "$report/record" --domain "$domain" >"$report/recorder.log" 2>&1 &
recorder_pid=$!
start_node usv_node build/usv_node/usv_node
start_node uav_node build/uav_node/uav_node
sleep 1  # in lockstep the simulator waits for the USV's reader: let it exist first
start_node sim_node build/sim/sim_node --scenario "$scenario_file"
if [ "$otter" = 1 ]; then
  port=
  for _ in $(seq 100); do
    port=$(sed -n 's/.*emulated on 127\.0\.0\.1:\([0-9]*\).*/\1/p' "$report/sim_node.log" | head -1)
    [ -n "$port" ] && break
    sleep 0.1
  done
  [ -n "$port" ] || { echo "sim_node did not open the Otter's interface" >&2; exit 1; }
  start_node otter_bridge build/bridges/otter/otter_bridge --port "$port"
fi
if [ "$px4" = 1 ]; then
  start_node px4_bridge build/bridges/px4/px4_bridge
fi

# A live line from usv_node's progress: state, distance to go, speed, tracking error.
ended="timeout after ${timeout_s} s"  # why the live loop ended (the outcome is the record's)
stopped_because=()
start=$(date +%s)
last_print=0
while true; do
  if grep -q "state: arrived" "$report/usv_node.log" 2>/dev/null; then ended="arrived"; break; fi
  for n in "${!pids[@]}"; do
    if ! kill -0 "${pids[$n]}" 2>/dev/null; then
      ended="$n exited early"
      stopped_because=(--stopped-because "$n exited early")
      break 2
    fi
  done
  now=$(date +%s)
  if [ $((now - start)) -ge "$timeout_s" ]; then break; fi
  if [ "$now" != "$last_print" ]; then
    line=$(grep -h "progress:" "$report/usv_node.log" 2>/dev/null | tail -n 1 | sed 's/.*progress: //' || true)
    if [ -t 1 ]; then
      printf '\r  [%3ds] %-110.110s' $((now - start)) "${line:-starting}"
    elif [ $(((now - start) % 5)) = 0 ]; then
      printf '  [%3ds] %s\n' $((now - start)) "${line:-starting}"
    fi
    last_print=$now
  fi
  sleep 0.2
done
[ -t 1 ] && echo
sleep 1  # a moment at the goal, then stop

declare -A codes
for n in "${!pids[@]}"; do kill -INT "${pids[$n]}" 2>/dev/null || true; done
for n in "${!pids[@]}"; do
  if wait "${pids[$n]}"; then codes[$n]=0; else codes[$n]=$?; fi
done
kill -INT "$recorder_pid" 2>/dev/null || true
wait "$recorder_pid" || true
pids=()
recorder_pid=
trap - EXIT

shm_after=$(ls /dev/shm | grep -c fastrtps || true)
# The outcome is the report's (tools/mission_report.hpp, mission_outcome): one
# rule for the demo, run_mission and the experiments.
hull_half_width=$(sed -n 's/^ *hull_half_width_m: *\([0-9.]*\).*/\1/p' "$report/config/usv_node.yaml" | head -1)
report_ok=0
outcome="unknown (make_report failed; the live loop ended: $ended)"
if made=$(build/tools/make_report --record "$report/record" --scenario "$scenario_file" --out "$report" \
    ${hull_half_width:+--hull-half-width "$hull_half_width"} ${stopped_because[@]+"${stopped_because[@]}"}); then
  report_ok=1
  outcome=$(printf '%s\n' "$made" | sed -n 's/^outcome: //p' | head -1)
fi
{
  echo "== What happened"
  echo "outcome: $outcome"
  echo "the run stopped: $ended"
  for n in sim_node uav_node usv_node $([ "$otter" = 1 ] && echo otter_bridge) $([ "$px4" = 1 ] && echo px4_bridge); do
    echo "$n: exit code ${codes[$n]}; $(grep -h "peer .* up" "$report/$n.log" | sed 's/.*peer \(.*\) up/\1/' | sort -u | tr '\n' ' ' | sed 's/ $//;s/ /, /g;s/^/discovered /')"
    grep -h "summary:" "$report/$n.log" | sed "s/.*summary: /  /"
  done
  echo "shared-memory files in /dev/shm: $shm_before before, $shm_after after"
  if [ "$report_ok" = 1 ]; then
    echo
    echo "== Report ($report: map.png, states.png, metrics.md, record/, logs)"
    sed -n '/^| figure/,/^$/p' "$report/metrics.md"
  else
    echo "report: make_report failed (see above)"
  fi
} | tee "$report/summary.txt"

all_ok=1
for n in "${!codes[@]}"; do [ "${codes[$n]}" = 0 ] || all_ok=0; done
case "$outcome" in
  collided*) exit 3 ;;
  aborted*) exit 4 ;;
  "timed out"*) exit 5 ;;
  arrived*) [ "$all_ok" = 1 ] && [ "$report_ok" = 1 ] || exit 1 ;;
  *) exit 1 ;;
esac
