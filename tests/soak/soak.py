#!/usr/bin/env python3
"""Soak of the live pipeline (run by hand or nightly, not in CI).

Starts `handguide-cli serve` on the KUKA RSI link with the headset server, plays the controller
with `rsi-sim` and a headset with `headset-sim`, and guides the KR 5 for --minutes (10 by
default) while injecting faults:
  - controller segments cycle through: clean, dropped packets, late packets, duplicates,
    garbage, a controller silent for 150 ms (past the link's loss timeout), and all of them
    together; every segment ends with a controller restart (a new
    rsi-sim after a pause), and a segment RSI stopped on its timeout restarts the same way;
  - headset sessions of 20-60 s, every other one killed (SIGKILL: a disconnect without a close);
  - CPU load (one busy loop per core, like a parallel build) through the third quarter, or
    --load CMD.
Reports late answers against the controller's timeout, the RSI answer latency, resident memory
of serve over time, joint-limit violations on the setpoints the controller received and
recovery after every fault. Prints a summary and writes the full report as JSON (--report).

  tests/soak/soak.py [--cli build/ci/app/handguide-cli] [--minutes 10] [--report soak.json]
"""
import argparse
import json
import math
import os
import random
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time
import xml.etree.ElementTree as ElementTree

SRDF = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "resources", "robots",
                    "kr5_arc", "urdf", "kr5_arc.srdf")


def srdf_home():
    """The bundled KR 5's home pose from its SRDF, as a --joints value (A1..A6 in file order)."""
    state = ElementTree.parse(SRDF).getroot().find("group_state[@name='home']")
    return ",".join(repr(float(joint.get("value"))) for joint in state.findall("joint"))


HOME = srdf_home()
FAULTS = [  # name, rsi-sim options
    ("clean", []),
    ("drop", ["--drop", "0.02"]),
    ("late", ["--delay-ms", "6", "--delay-every", "25"]),
    ("duplicate", ["--duplicate", "0.02"]),
    ("garbage", ["--garbage", "0.02"]),
    ("stall", ["--stall-ms", "150", "--stall-every", "2500"]),  # silent past the loss timeout
    ("all", ["--drop", "0.01", "--duplicate", "0.01", "--garbage", "0.01", "--delay-ms", "6",
             "--delay-every", "50"]),
]


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def run_json(cmd):
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


class Soak:
    def __init__(self, args):
        self.args = args
        self.cli = args.cli
        self.work = tempfile.mkdtemp(prefix="hg_soak_")
        self.duration = args.minutes * 60.0
        self.rsi_port, self.headset_port = free_port(), free_port()
        self.start = time.monotonic()
        self.stop = threading.Event()
        self.lock = threading.Lock()
        self.q = [float(x) for x in HOME.split(",")]
        self.segments, self.sessions, self.rss, self.states = [], [], [], []
        self.restarts = []  # (restart time, first "connected" state after it)
        model = run_json([self.cli, "model", "info"])
        self.v_limit = [j["velocity"] for j in model["joints"]]

    def now(self):
        return time.monotonic() - self.start

    # --- controller -----------------------------------------------------------------------
    def controller(self):
        k = 0
        while self.now() < self.duration - 5:
            name, options = FAULTS[k % len(FAULTS)]
            seconds = min(self.args.segment_s, self.duration - self.now())
            trace = os.path.join(self.work, f"trace_{k}.csv")
            started = self.now()
            result = subprocess.run(
                [self.cli, "rsi-sim", "--connect", f"127.0.0.1:{self.rsi_port}",
                 "--cycle-ms", str(self.args.cycle_ms), "--duration", f"{seconds:.1f}",
                 "--trace", trace, "--seed", str(k + 1)] + options,
                capture_output=True, text=True)
            summary = json.loads(result.stdout) if result.stdout.strip() else {}
            summary.update(fault=name, started_s=started, exit=result.returncode,
                           trace_ratio=self.trace_velocity_ratio(trace))
            with self.lock:
                self.segments.append(summary)
            k += 1
            time.sleep(self.args.restart_gap_s)  # the controller restarts
            with self.lock:
                self.restarts.append({"at_s": self.now(), "recovered_after_s": None})

    def trace_velocity_ratio(self, trace):
        """Largest joint speed over its own limit on the setpoints the controller applied, cycle
        by cycle (after a late answer the PC sends the missed setpoint again: no double step)."""
        try:
            rows = [list(map(float, line.split(","))) for line in open(trace).read().split("\n")[1:]
                    if line]
        except OSError:
            return None
        worst = 0.0
        for a, b in zip(rows, rows[1:]):
            dt = b[0] - a[0]
            if dt <= 0:
                continue
            for i, limit in enumerate(self.v_limit):
                worst = max(worst, abs(b[i + 1] - a[i + 1]) / dt / limit)
        return worst

    # --- headset --------------------------------------------------------------------------
    def track(self, seconds, seed):
        """A hand holding link_3 where it is now, pushing it around slowly at 90 Hz."""
        with self.lock:
            q = ",".join(repr(v) for v in self.q)
        T = run_json([self.cli, "fk", "--joints", q, "--link", "link_3"])["T"]
        local = (0.15, 0.0, 0.02)
        p = [sum(T[4 * r + c] * local[c] for c in range(3)) + T[4 * r + 3] for r in range(3)]
        rng = random.Random(seed)
        w = [rng.uniform(0.3, 0.9) for _ in range(3)]
        path = os.path.join(self.work, f"track_{seed}.jsonl")
        with open(path, "w") as out:
            for i in range(int(seconds * 90)):
                t = i / 90.0
                hand = [p[0] + 0.05 * math.sin(w[0] * t), p[1] + 0.05 * math.sin(w[1] * t),
                        p[2] + 0.04 * math.sin(w[2] * t)]
                out.write(json.dumps({"t": t, "hand": hand, "hold": True}) + "\n")
        return path

    def headset(self):
        n = 0
        while self.now() < self.duration - 10:
            seconds = min(random.Random(n).uniform(20, 60), self.duration - self.now() - 5)
            killed = n % 2 == 1
            path = self.track(seconds + 5, n)
            connected = self.now()
            proc = subprocess.Popen(
                [self.cli, "headset-sim", "--connect", f"ws://127.0.0.1:{self.headset_port}",
                 "--token-file", os.path.join(self.work, "token"), "--track", path,
                 # a session that starts while RSI is down plays once the robot is back
                 "--wait-for-robot", "120"],
                stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
            if killed:
                threading.Timer(seconds, lambda p=proc: p.kill()).start()
            engaged = None
            for line in proc.stdout:
                try:
                    message = json.loads(line)
                except ValueError:
                    continue
                if message.get("type") != "state":
                    continue
                t = self.now()
                with self.lock:
                    self.q = message["q"]
                    self.states.append((t, message["robot_link"], message["motion"]))
                    for r in self.restarts:
                        if r["recovered_after_s"] is None and t > r["at_s"] and \
                                message["robot_link"] == "connected":
                            r["recovered_after_s"] = t - r["at_s"]
                if engaged is None and message.get("held_link"):
                    engaged = t - connected
            proc.wait()
            with self.lock:
                self.sessions.append({"started_s": connected, "seconds": seconds,
                                      "killed": killed, "engaged_after_s": engaged,
                                      "exit": proc.returncode})
            n += 1
            time.sleep(1.0)

    # --- load and memory ------------------------------------------------------------------
    def load(self):
        begin, end = self.duration * 0.5, self.duration * 0.75
        while self.now() < begin and not self.stop.is_set():
            time.sleep(0.5)
        if self.args.load:
            procs = [subprocess.Popen(self.args.load, shell=True, stdout=subprocess.DEVNULL,
                                      stderr=subprocess.DEVNULL, start_new_session=True)]
        else:
            procs = [subprocess.Popen([sys.executable, "-c", "while True: pass"])
                     for _ in range(os.cpu_count() or 2)]
        self.load_window = (self.now(), None)
        while self.now() < end and not self.stop.is_set():
            time.sleep(0.5)
        for p in procs:
            try:
                os.killpg(p.pid, signal.SIGKILL) if self.args.load else p.kill()
            except OSError:
                pass
        self.load_window = (self.load_window[0], self.now())

    def memory(self, pid):
        while not self.stop.is_set():
            try:
                for line in open(f"/proc/{pid}/status"):
                    if line.startswith("VmRSS:"):
                        self.rss.append((self.now(), int(line.split()[1])))
            except OSError:
                return
            time.sleep(5)

    # --- run ------------------------------------------------------------------------------
    def run(self):
        token = os.path.join(self.work, "token")
        serve = subprocess.Popen(
            [self.cli, "serve", "--robot", f"rsi:127.0.0.1:{self.rsi_port}", "--headset",
             f"127.0.0.1:{self.headset_port}", "--token-file", token, "--world-base", "0,0,0,0",
             "--duration", str(int(self.duration + 10))],
            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        for _ in range(100):
            if os.path.exists(token) and os.path.getsize(token) > 0:
                break
            time.sleep(0.1)
        self.start = time.monotonic()
        threads = [threading.Thread(target=f, daemon=True)
                   for f in (self.controller, self.headset, self.load)]
        threads.append(threading.Thread(target=self.memory, args=(serve.pid,), daemon=True))
        for t in threads:
            t.start()
        for t in threads[:2]:
            t.join()
        self.stop.set()
        out, _ = serve.communicate(timeout=60)
        return self.report(json.loads(out) if out.strip() else {})

    def report(self, served):
        link = served.get("link", {})
        by_fault = {}
        for s in self.segments:
            f = by_fault.setdefault(s["fault"], {"segments": 0, "cycles": 0, "late_answers": 0,
                                                 "max_late_in_segment": 0, "timeout_stops": 0,
                                                 "round_trip_p99_us": 0.0,
                                                 "round_trip_max_us": 0.0,
                                                 "velocity_ratio": 0.0})
            f["segments"] += 1
            f["cycles"] += s.get("cycles", 0)
            f["late_answers"] += s.get("late_answers", 0)
            f["max_late_in_segment"] = max(f["max_late_in_segment"], s.get("late_answers", 0))
            f["timeout_stops"] += 1 if s.get("stopped_on_timeout") else 0
            rt = s.get("round_trip_us", {})
            f["round_trip_p99_us"] = max(f["round_trip_p99_us"], rt.get("p99", 0.0))
            f["round_trip_max_us"] = max(f["round_trip_max_us"], rt.get("max", 0.0))
            f["velocity_ratio"] = max(f["velocity_ratio"], s.get("trace_ratio") or 0.0)
        warm = [kb for t, kb in self.rss if t >= 60]
        rss = {"samples": len(self.rss), "first_kb": self.rss[0][1] if self.rss else 0,
               "after_warmup_kb": warm[0] if warm else 0, "last_kb": warm[-1] if warm else 0,
               "max_kb": max((kb for _, kb in self.rss), default=0)}
        if len(warm) >= 4:
            half = len(warm) // 2
            rss["growth_after_warmup_kb"] = statistics.median(warm[half:]) - \
                statistics.median(warm[:half])
        # Each joint against its own limit (serve's per-joint fractions of the generator's
        # limits), never the largest speed against the fastest joint's limit.
        speed_fractions = served.get("peak_speed_fraction") or []
        acceleration_fractions = served.get("peak_acceleration_fraction") or []
        violations = {
            "link_peak_speed_fraction": max(speed_fractions, default=0.0),
            "link_peak_acceleration_fraction": max(acceleration_fractions, default=0.0),
            "joints_reported": len(speed_fractions),
            "controller_velocity_ratio": max((s.get("trace_ratio") or 0.0
                                              for s in self.segments), default=0.0),
            "rejected_targets": link.get("rejected_targets"),
        }
        violations["count"] = int(violations["controller_velocity_ratio"] > 1.0 + 1e-6) + \
            sum(int(f > 1.0 + 1e-9) for f in speed_fractions + acceleration_fractions) + \
            int(len(speed_fractions) != len(self.v_limit))
        restarts = [r for r in self.restarts if r["at_s"] < self.duration - 5]
        report = {
            "minutes": self.args.minutes, "cycle_ms": self.args.cycle_ms,
            "controller_timeout": 100, "faults": by_fault,
            "serve": {"link": link, "stops": served.get("stops"),
                      "input_losses": served.get("input_losses"),
                      "peak_joint_speed_rad_s": served.get("peak_joint_speed_rad_s"),
                      "peak_joint_acceleration_rad_s2":
                          served.get("peak_joint_acceleration_rad_s2"),
                      "headset": {k: served.get("headset", {}).get(k)
                                  for k in ("messages", "malformed", "refused")}},
            "controller_restarts": {
                "count": len(restarts),
                "recovered": sum(r["recovered_after_s"] is not None for r in restarts),
                "worst_recovery_s": max((r["recovered_after_s"] or 0 for r in restarts),
                                        default=0)},
            "headset_sessions": {
                "count": len(self.sessions),
                "killed": sum(s["killed"] for s in self.sessions),
                "engaged": sum(s["engaged_after_s"] is not None for s in self.sessions),
                "worst_engage_s": max((s["engaged_after_s"] or 0 for s in self.sessions),
                                      default=0)},
            "load_window_s": getattr(self, "load_window", None),
            "rss": rss, "limit_violations": violations,
            "segments": self.segments, "sessions": self.sessions,
            "rss_series": self.rss,
        }
        return report


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--cli", default="build/ci/app/handguide-cli")
    parser.add_argument("--minutes", type=float, default=10.0)
    parser.add_argument("--segment-s", type=float, default=40.0,
                        help="seconds of each controller segment (one fault kind)")
    parser.add_argument("--restart-gap-s", type=float, default=0.5,
                        help="pause between controllers (the restart)")
    parser.add_argument("--cycle-ms", type=int, default=4, choices=(4, 12))
    parser.add_argument("--load", default="", help="command for the load phase (default: "
                        "one busy loop per core)")
    parser.add_argument("--report", default="soak.json")
    args = parser.parse_args()
    report = Soak(args).run()
    with open(args.report, "w") as out:
        json.dump(report, out, indent=1)
    link = report["serve"]["link"]
    print(f"soak: {args.minutes:g} min at {args.cycle_ms} ms, report in {args.report}")
    print(f"  link: {link.get('cycles')} cycles, late answers {link.get('late_answers')}, "
          f"bad packets {link.get('bad_packets')}, link losses {link.get('link_losses')}, "
          f"answer latency µs {link.get('latency_us')}")
    for name, f in report["faults"].items():
        print(f"  {name:>9}: {f['segments']} segments, {f['cycles']} cycles, late {f['late_answers']}"
              f" (worst segment {f['max_late_in_segment']} of timeout 100), timeout stops "
              f"{f['timeout_stops']}, round trip p99 {f['round_trip_p99_us']:.0f} µs max "
              f"{f['round_trip_max_us']:.0f} µs, joint speed/limit {f['velocity_ratio']:.3f}")
    r, h, m = report["controller_restarts"], report["headset_sessions"], report["rss"]
    print(f"  controller restarts: {r['recovered']}/{r['count']} recovered "
          f"(worst {r['worst_recovery_s']:.2f} s)")
    print(f"  headset sessions: {h['engaged']}/{h['count']} engaged ({h['killed']} killed), "
          f"worst {h['worst_engage_s']:.2f} s")
    print(f"  serve RSS: {m['first_kb']} kB at start, {m['after_warmup_kb']} kB after warm-up, "
          f"{m['last_kb']} kB at the end, growth after warm-up "
          f"{m.get('growth_after_warmup_kb', 'n/a')} kB")
    v = report["limit_violations"]
    print(f"  limit violations: {v['count']} (controller speed/limit "
          f"{v['controller_velocity_ratio']:.3f}, link peak "
          f"{v['link_peak_speed_fraction']:.3f} of its own joint limit, acceleration "
          f"{v['link_peak_acceleration_fraction']:.3f})")
    ok = v["count"] == 0 and r["recovered"] == r["count"] and h["engaged"] == h["count"]
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
