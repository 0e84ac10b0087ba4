#!/usr/bin/env bash
# Headset latency benchmark (not a test), end to end on loopback with `rsi-sim` as the KUKA
# controller, two figures per run from `serve --latency-probe`:
# - arrival → answer: from the hub's receive of a hand message to the first RSI answer whose
#   correction the target it posted changed (core/link/target_latency_probe.hpp): the session,
#   guidance, the wait for the controller's next packet (0–4 ms) and the generator's step;
#   the goal is p99 within one cycle plus 2 ms;
# - hand → mailbox (the old figure): from the hand message sent by headset-sim, stamped with
#   this machine's steady clock (--steady-stamps), to its target posted to the link's mailbox:
#   the WebSocket, the server's event loop, the session, guidance.
# Each is printed in µs and as a share of the RSI cycle.
#
# Scheduling (core/link/realtime.hpp): serve's RSI cycle thread runs SCHED_FIFO 50 and its event
# loop (the headset hub) SCHED_FIFO 40, and `rsi-sim`, which plays the controller (a KR C4 keeps
# its clock on its own machine), runs SCHED_FIFO 50, all with locked memory, when the process is
# allowed to (else each says so once on stderr). Each run prints what the threads got.
# HANDGUIDE_NO_REALTIME=1 in the environment measures without (the figures before).
#
# Runs twice: idle, then under load (default: one busy loop per core; --load "CMD" runs CMD
# instead, e.g. a niced 2-job build). Prints p50/p99/max per run and the loaded/idle ratio.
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
home=home  # the SRDF's named pose (resources/robots/kr5_arc/urdf/kr5_arc.srdf)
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
  "$cli" rsi-sim --connect "127.0.0.1:$rsi" --duration $((seconds + 20)) > "$work/$label.rsi-sim.json" 2>&1 &
  local controller=$!
  for _ in $(seq 100); do [[ -s "$work/token" ]] && break; sleep 0.1; done
  sleep 1
  local scheduling=""
  for task in /proc/$served/task/* /proc/$controller/task/*; do
    local name; name=$(cat "$task/comm" 2>/dev/null) || continue
    case $name in handguide-cli|hg-rsi)
      scheduling+=" $name $(chrt -p "${task##*/}" | sed -n 's/.*policy: //p;s/.*priority: //p' | tr '\n' ' ')" ;;
    esac
  done
  "$cli" headset-sim --connect "ws://127.0.0.1:$port" --token-file "$work/token" \
    --track "$work/track.jsonl" --steady-stamps --quiet-state > /dev/null
  echo "$label scheduling (serve's event loop, its hg-rsi cycle, rsi-sim):$scheduling"
  local status=0
  wait $served || status=$?
  if ! kill $controller 2>/dev/null; then  # the controller ended before serve did: say why
    python3 - "$work/$label.rsi-sim.json" "$label" <<'PY'
import json, sys
try: r = json.load(open(sys.argv[1]))
except ValueError: r = None
print(f"  {sys.argv[2]}: rsi-sim ended first: " + (
    f"stopped_on_timeout {r['stopped_on_timeout']}, late answers {r['late_answers']} of {r['cycles']} cycles"
    if r else open(sys.argv[1]).read().strip()))
PY
  fi
  if [[ ! -s "$work/$label.json" ]]; then  # 4: no state from the robot; 5: the link was lost
    echo "$label: serve printed no summary (exit status $status; load average $(cut -d' ' -f1-3 /proc/loadavg))"
    return
  fi
  python3 - "$work/$label.json" "$label" "$(cut -d' ' -f1-3 /proc/loadavg)" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); l = s["link"]
def line(name, h):
    return (f"  {name:<17} {h['count']:>5}  p50 {h['p50']:7.0f} µs ({h['p50_cycles']:.2f} cycles)  "
            f"p99 {h['p99']:7.0f} µs ({h['p99_cycles']:.2f})  max {h['max']:7.0f} µs ({h['max_cycles']:.2f})")
print(f"{sys.argv[2]} (load average {sys.argv[3]}; RSI answers p99 {l['latency_us']['p99']:.0f} µs, "
      f"late {l['late_answers']} of {l['cycles']}):")
print(line("arrival → answer", s["headset"]["arrival_to_answer_us"]))
print(line("hand → mailbox", s["headset"]["hand_to_mailbox_us"]))
goal = s["headset"]["arrival_to_answer_us"]["cycle_us"] + 2000
p99 = s["headset"]["arrival_to_answer_us"]["p99"]
print(f"  goal p99 ≤ one cycle + 2 ms = {goal:.0f} µs: {'met' if p99 <= goal else 'not met'}")
PY
}

run idle
if [[ -n "$load" ]]; then
  bash -c "$load" > /dev/null 2>&1 &
else
  for _ in $(seq "$(nproc)"); do (while :; do :; done) & done
fi
run loaded
[[ -s "$work/idle.json" && -s "$work/loaded.json" ]] || exit 1
python3 - "$work/idle.json" "$work/loaded.json" <<'PY'
import json, sys
runs = [json.load(open(f))["headset"] for f in sys.argv[1:3]]
for key, name in (("arrival_to_answer_us", "arrival → answer"), ("hand_to_mailbox_us", "hand → mailbox")):
    idle, loaded = (r[key] for r in runs)
    print(f"  {name} loaded / idle: p50 {loaded['p50'] / max(idle['p50'], 1):.2f}×, "
          f"p99 {loaded['p99'] / max(idle['p99'], 1):.2f}×")
PY
