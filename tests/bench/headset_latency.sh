#!/usr/bin/env bash
# Headset link latency benchmark (not a test): the time from a hand message sent by the headset
# to the setpoint handed to the KUKA RSI link, end to end on loopback — the WebSocket, the
# server's event loop, the session, guidance — with `rsi-sim` as the controller. headset-sim
# stamps each hand message with this machine's steady clock (--steady-stamps) and
# `serve --latency-probe` measures now − t when the message hands its setpoint to the link.
#
# Runs twice: idle, then under CPU load (default: one busy loop per core, as a parallel build
# loads the machine; --load "CMD" runs CMD instead, e.g. a real build). Prints p50/p99/max per
# run and the loaded/idle ratio.
#
#   tests/bench/headset_latency.sh [--cli build/ci/app/handguide-cli] [--seconds 20] [--load CMD]
set -euo pipefail
cli=build/ci/app/handguide-cli
seconds=20
load=""
while [[ $# -gt 0 ]]; do
  case $1 in
    --cli) cli=$2; shift 2 ;;
    --seconds) seconds=$2; shift 2 ;;
    --load) load=$2; shift 2 ;;
    *) echo "usage: $0 [--cli PATH] [--seconds S] [--load CMD]" >&2; exit 2 ;;
  esac
done
work=$(mktemp -d)
trap 'rm -rf "$work"; jobs -p | xargs -r kill 2>/dev/null || true' EXIT

free_port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'; }

# A push on link_3 from the KR 5's home pose at 90 Hz (a headset's hand-tracking rate).
home="0,-1.5707963267948966,1.5707963267948966,0,1.5707963267948966,0"
T=$("$cli" fk --joints "$home" --link link_3)
python3 - "$T" "$seconds" > "$work/track.jsonl" <<'PY'
import json, math, sys
T = json.loads(sys.argv[1])["T"]; seconds = float(sys.argv[2])
local = (0.15, 0.0, 0.02)
p = [T[4*r+0]*local[0] + T[4*r+1]*local[1] + T[4*r+2]*local[2] + T[4*r+3] for r in range(3)]
for i in range(int(seconds * 90)):
    t = i / 90.0
    q = [p[0] + 0.05 * math.sin(0.7 * t), p[1] + 0.05 * math.sin(0.5 * t), p[2] + 0.04 * math.sin(0.9 * t)]
    print(json.dumps({"t": t, "hand": q, "hold": True}))
PY

run() {
  local label=$1 port rsi
  port=$(free_port); rsi=$(free_port)
  rm -f "$work/token"
  "$cli" serve --robot "rsi:127.0.0.1:$rsi" --headset "127.0.0.1:$port" --token-file "$work/token" \
    --world-base 0,0,0,0 --duration $((seconds + 8)) --latency-probe > "$work/$label.json" 2>/dev/null &
  local served=$!
  "$cli" rsi-sim --connect "127.0.0.1:$rsi" --duration $((seconds + 20)) > /dev/null 2>&1 &
  local controller=$!
  for _ in $(seq 100); do [[ -s "$work/token" ]] && break; sleep 0.1; done
  sleep 1
  "$cli" headset-sim --connect "ws://127.0.0.1:$port" --token-file "$work/token" \
    --track "$work/track.jsonl" --steady-stamps --quiet-state > /dev/null
  wait $served || true
  kill $controller 2>/dev/null || true
  python3 - "$work/$label.json" "$label" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); h = s["headset"]["hand_latency_us"]; l = s["link"]
print(f"{sys.argv[2]:>7}: {h['count']} hand messages  p50 {h['p50']:.0f} µs  p99 {h['p99']:.0f} µs  "
      f"max {h['max']:.0f} µs   (RSI answers p99 {l['latency_us']['p99']:.0f} µs, late {l['late_answers']} of {l['cycles']})")
PY
}

run idle
if [[ -n "$load" ]]; then
  bash -c "$load" > /dev/null 2>&1 &
else
  for _ in $(seq "$(nproc)"); do (while :; do :; done) & done
fi
run loaded
python3 - "$work/idle.json" "$work/loaded.json" <<'PY'
import json, sys
idle, loaded = (json.load(open(f))["headset"]["hand_latency_us"] for f in sys.argv[1:3])
print(f"  ratio: p50 {loaded['p50'] / max(idle['p50'], 1):.2f}×, p99 {loaded['p99'] / max(idle['p99'], 1):.2f}× (loaded / idle)")
PY
