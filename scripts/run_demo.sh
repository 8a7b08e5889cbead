#!/usr/bin/env bash
# The demo from nothing: installs what is missing, builds, then starts
# sim_node, uav_node and usv_node as three processes talking over Fast DDS on
# loopback, shows them find each other and work together until the USV reaches
# the scenario's goal (or a timeout), stops them cleanly and says what happened.
# Usage (as root on Debian 12): bash scripts/run_demo.sh [timeout_s]
# Environment: TANDEM_DOMAIN_ID (default 0), REPORT_DIR (default report/demo).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
root=$(pwd)
timeout_s=${1:-90}

bash scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build -j2 --target sim_node uav_node usv_node

domain=${TANDEM_DOMAIN_ID:-0}
report=${REPORT_DIR:-$root/report/demo}
mkdir -p "$report"
rm -f "$report"/*.log
shm_before=$(ls /dev/shm | grep -c fastrtps || true)

declare -A pids
start_node() {  # name, binary
  "$2" --config "config/$1.yaml" --domain "$domain" >"$report/$1.log" 2>&1 &
  pids[$1]=$!
}
stop_all() {
  for n in "${!pids[@]}"; do kill -INT "${pids[$n]}" 2>/dev/null || true; done
  for n in "${!pids[@]}"; do wait "${pids[$n]}" 2>/dev/null || true; done
  [ -n "${tail_pid:-}" ] && kill "$tail_pid" 2>/dev/null || true
}
trap stop_all EXIT

echo "== Tandem demo on DDS domain $domain (loopback + shared memory only); logs in $report"
start_node sim_node build/sim/sim_node
start_node uav_node build/uav_node/uav_node
start_node usv_node build/usv_node/usv_node
tail -q -n +1 -F "$report"/sim_node.log "$report"/uav_node.log "$report"/usv_node.log 2>/dev/null &
tail_pid=$!

outcome="timeout after ${timeout_s} s"
for ((i = 0; i < timeout_s * 10; i++)); do
  if grep -q "state: arrived" "$report/usv_node.log" 2>/dev/null; then outcome="arrived"; break; fi
  for n in "${!pids[@]}"; do
    if ! kill -0 "${pids[$n]}" 2>/dev/null; then outcome="$n exited early"; break 2; fi
  done
  sleep 0.1
done
sleep 1  # a moment at the goal, then stop

declare -A codes
for n in "${!pids[@]}"; do kill -INT "${pids[$n]}" 2>/dev/null || true; done
for n in "${!pids[@]}"; do
  if wait "${pids[$n]}"; then codes[$n]=0; else codes[$n]=$?; fi
done
kill "$tail_pid" 2>/dev/null || true
wait "$tail_pid" 2>/dev/null || true
pids=()
trap - EXIT

shm_after=$(ls /dev/shm | grep -c fastrtps || true)
{
  echo "== What happened"
  echo "outcome: $outcome"
  for n in sim_node uav_node usv_node; do
    echo "$n: exit code ${codes[$n]}; $(grep -h "peer .* up" "$report/$n.log" | sed 's/.*peer \(.*\) up/\1/' | sort -u | tr '\n' ' ' | sed 's/ $//;s/ /, /g;s/^/discovered /')"
    grep -h "summary:" "$report/$n.log" | sed "s/.*summary: /  /"
  done
  echo "shared-memory files in /dev/shm: $shm_before before, $shm_after after"
} | tee "$report/summary.txt"

[ "$outcome" = "arrived" ] && [ "${codes[sim_node]}" = 0 ] && [ "${codes[uav_node]}" = 0 ] &&
  [ "${codes[usv_node]}" = 0 ]
