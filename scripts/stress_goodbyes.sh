#!/bin/bash
# Peers saying goodbye to a long-lived participant, over and over: a stress of
# Fast DDS's removal of a remote participant against that participant's lease
# check (see docs/reliability_and_security.md, "Fast DDS 2.9.1 and a peer leaving").
#   bash scripts/stress_goodbyes.sh [CYCLES] [PEERS] [PARTICIPANT_LEASE_S] [DOMAIN]
# Needs a build (build/tests/dds_probe). Prints how many processes aborted.
set -u
cycles=${1:-150}
peers=${2:-3}
lease=${3:-0.2}
domain=${4:-230}
probe="$(cd "$(dirname "$0")/.." && pwd)/build/tests/dds_probe"
[ -x "$probe" ] || { echo "no $probe: build first" >&2; exit 2; }
logs=$(mktemp -d)
trap 'kill -TERM $(jobs -p) 2>/dev/null; wait; rm -rf "$logs"' EXIT

start_observer() {
  "$probe" heartbeat --domain "$domain" --participant-lease-s "$lease" >"$logs/observer.log" 2>&1 &
  observer=$!
}

observer_aborts=0
peer_aborts=0
start_observer
for cycle in $(seq 1 "$cycles"); do
  pids=()
  for k in $(seq 1 "$peers"); do
    "$probe" heartbeat --domain "$domain" --participant-lease-s "$lease" >"$logs/peer$k.log" 2>&1 &
    pids+=($!)
  done
  sleep 1.2
  kill -TERM "${pids[@]}"
  for k in "${!pids[@]}"; do
    if ! wait "${pids[$k]}"; then
      peer_aborts=$((peer_aborts + 1))
      echo "cycle $cycle: a peer exited abnormally: $(grep -h Assertion "$logs/peer$((k + 1)).log")"
    fi
  done
  sleep 0.3
  if ! kill -0 "$observer" 2>/dev/null; then
    wait "$observer"
    echo "cycle $cycle: the long-lived participant exited ($?): $(grep -h Assertion "$logs/observer.log")"
    observer_aborts=$((observer_aborts + 1))
    start_observer
  fi
done
kill -TERM "$observer"
wait "$observer" || observer_aborts=$((observer_aborts + 1))
echo "cycles $cycles, peers $peers, participant lease $lease s: long-lived participant aborted $observer_aborts times, peers $peer_aborts times"
