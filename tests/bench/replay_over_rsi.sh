#!/bin/sh
# Issue 18's measurement: taught trajectories (15 and 40 waypoints, waypoints near the wrist
# singularity and 2 mrad steps) go from-csv → retime (TCP cap 0.25 m/s) → replay over RSI
# against rsi-sim on loopback at several speed overrides; rsi-sim traces every 4 ms setpoint
# and check-trace measures the worst distance of a taught waypoint to the traced path, the end
# error and the finite-difference peaks against the limits. One JSON line per run.
#   tests/bench/replay_over_rsi.sh [build/ci/app/handguide-cli] [speeds...]
# WAYPOINTS="15" runs one of the two; KEEP_DIR=DIR keeps the files (trace.csv, ...) there.
set -eu
cli=${1:-build/ci/app/handguide-cli}
[ $# -gt 0 ] && shift
speeds=${*:-100 30 10}
data=$(dirname "$0")/../data/trajectory
if [ -n "${KEEP_DIR:-}" ]; then
  work=$KEEP_DIR
  mkdir -p "$work"
else
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
fi
port=$((49000 + $$ % 500))
for n in ${WAYPOINTS:-15 40}; do
  "$cli" trajectory from-csv "$data/taught_$n.csv" --out "$work/taught.json" >/dev/null
  "$cli" trajectory retime "$work/taught.json" --tcp-cap 0.25 --out "$work/retimed.json" >/dev/null
  for speed in $speeds; do
    "$cli" trajectory replay "$work/retimed.json" --robot "rsi:127.0.0.1:$port" --speed "$speed" \
      --yes >"$work/replay.json" &
    sleep 0.3
    "$cli" rsi-sim --connect "127.0.0.1:$port" --duration 0 --timeout 1000 \
      --trace "$work/trace.csv" >"$work/sim.json" || true  # exit 3: RSI stopped after the replay
    wait
    "$cli" trajectory check-trace "$work/taught.json" --trace "$work/trace.csv" |
      python3 -c "import json, sys
c = json.load(sys.stdin); r = json.load(open('$work/replay.json')); s = json.load(open('$work/sim.json'))
print(json.dumps({'waypoints': $n, 'speed_percent': $speed, 'finished': r['finished'],
  'worst_waypoint_deg': c['worst_waypoint_distance_deg'], 'end_error_deg': c['end_error_deg'],
  'velocity_ratio': c['velocity_ratio'], 'acceleration_ratio': c['acceleration_ratio'],
  'jerk_ratio': c['jerk_ratio'], 'peak_tcp_mps': c['peak_tcp_speed_mps'],
  'play_s': r['play_s'], 'late_answers': r['link']['late_answers'] + s['stale_answers'],
  'link_losses': r['link']['link_losses'],
  'message': r['state_message']}))"
  done
done
