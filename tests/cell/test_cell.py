"""lindelta_ctrl serve's resident controller driven over loopback by an
independent client (Python websockets), one case per ctest test:

  must_show    enable; 20 moves and 5 pick-and-place cycles queued while
               subscribed, each reached within 0.1 mm; override 1 → 0.5 → 0 → 1
               during a move (same path, longer, halted on the path at 0); jog;
               stop; a jog's dead-man; a client cut off mid-jog; shutdown.
  hostile      malformed JSON, wrong types, NaN, unknown methods and params,
               out-of-range override, unreachable and singular targets, calls in
               the wrong state: each reply checked, nothing moves.
  contention   two clients contending for control; stop from the one without it.
  faults       a simulated drive fault: error_stop, the fault notification and
               status, queued jobs faulted, reset back to disabled, enable again.
  signal       SIGTERM while moving: stop on the path, power off, exit 0, record.
  homing       incremental encoders, the sliders at power-up elsewhere than
               count 0 says: enable refused not_homed, move not_enabled; home
               (homing, then disabled, every drive homed); enable and a move
               reached; an encoder EMCY loses node 2's reference (homed false,
               enable refused naming it), a reboot node 3's; absolute
               encoders: homed null, home not_available.
  allocations  the cycle thread allocates nothing while clients flood status,
               send malformed frames, subscribe at 1 kHz, queue jobs and jog.
  soak         unpaced cycles with jobs queued all along: memory flat, the
               record rotated within its bound.
"""
import argparse
import asyncio
import json
import math
import os
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cell_client import CellServer, Client, percentiles  # noqa: E402

ARGS = None
START = (0.0, 0.0, -0.85)


def dist(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))


def off_line(p, a, b):
    u = [y - x for x, y in zip(a, b)]
    n = math.sqrt(sum(x * x for x in u))
    u = [x / n for x in u]
    d = [y - x for x, y in zip(a, p)]
    k = sum(x * y for x, y in zip(d, u))
    return math.sqrt(sum((x - k * y) ** 2 for x, y in zip(d, u)))


def server(*args, extra="", edit=None):
    return CellServer(ARGS.server, ARGS.source, *args, extra=extra, edit=edit)


async def enabled_client(srv, topics=("state", "motion", "done", "fault"), rate=250):
    c = await Client.connect(srv.url)
    await c.result("subscribe", {"topics": list(topics), "rate": rate})
    r = await c.result("enable")
    assert r["state"] == "standby", r
    return c


PERIOD = 1e-3  # config/lindelta.yaml: 1 kHz


def speed(samples):
    """Platform speeds between successive motion samples: (t, m/s), over the
    cycles between them (the simulated robot moves one period a cycle; the
    wall-clock t of a late cycle and the one that catches up are closer)."""
    out = []
    for a, b in zip(samples, samples[1:]):
        if a["platform"] and b["platform"] and b["cycle"] > a["cycle"]:
            out.append((b["t"], dist(a["platform"], b["platform"]) / ((b["cycle"] - a["cycle"]) * PERIOD)))
    return out


TARGETS = [(0.05 * math.cos(k * 0.9), 0.05 * math.sin(k * 0.9), -0.87 - 0.003 * (k % 7)) for k in range(20)]


async def queue_jobs(c):
    futs = [c.send("move", {"to": list(t)}) for t in TARGETS]
    for k in range(5):
        futs.append(c.send("pick_place", {"pick": [0.04, -0.03, -0.9], "place": [-0.04, 0.03, -0.88],
                                          "lift": 0.03, "payload": 0.2}))
    replies = [await asyncio.wait_for(f, 30) for f in futs]
    for r in replies:
        assert "result" in r, r
    ids = [r["result"]["id"] for r in replies]
    assert ids == sorted(ids) and len(set(ids)) == 25, ids
    return ids, replies


async def check_jobs(c, ids):
    done = await wait_done(c, ids)
    for i, t in zip(ids, TARGETS + [(-0.04, 0.03, -0.88)] * 5):
        d = done[i]
        assert d["outcome"] == "reached", d
        assert dist(d["target"], t) < 1e-9, (d, t)  # the target echoed at 9 significant digits
        assert d["error"] < 1e-4, f"job {i}: reached {d['at']} for {t}: {d['error'] * 1e3:.4f} mm off"
    worst = max(done[i]["error"] for i in ids)
    print(f"25 jobs reached, worst |at - target| = {worst * 1e3:.4f} mm")
    starts = [done[i]["t_start"] for i in ids]
    assert starts == sorted(starts), "jobs ran out of order"


async def wait_done(c, ids, timeout=120):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        done = {d["id"]: d for d in c.notes.get("done", [])}
        if all(i in done for i in ids):
            return done
        await asyncio.sleep(0.02)
    raise AssertionError(f"jobs not done: {[i for i in ids if i not in done]}")


async def override_during_a_move(c):
    a, b = (-0.08, -0.04, -0.87), (0.08, 0.05, -0.93)
    await c.result("move", {"to": list(a)})
    first = await c.result("move", {"to": list(b), "profile": "jerk-limited"})
    planned = first["duration"]
    assert planned > 0.2, f"the override move is too short to show the ramps: {planned} s"
    n0 = len(c.notes.get("motion", []))
    await c.wait_note("motion", lambda m: m["job"] == first["id"], since=n0)
    assert (await c.result("override", {"factor": 0.5}))["factor"] == 0.5
    await asyncio.sleep(0.1)  # serve.override_ramp 0.2: 1 -> 0.5 takes 0.1 s
    await c.result("override", {"factor": 0})
    await asyncio.sleep(0.6)
    halt_from = len(c.notes["motion"])
    await asyncio.sleep(0.4)
    halted = [m for m in c.notes["motion"][halt_from:] if m["job"] == first["id"]]
    assert len(halted) > 50, "the job ended before override 0 halted it"
    await c.result("override", {"factor": 1})
    done = (await wait_done(c, [first["id"]]))[first["id"]]
    assert done["outcome"] == "reached" and done["error"] < 1e-4, done
    took = done["t_end"] - done["t_start"]
    assert took > planned + 0.5, f"override 0.5 and 0 did not stretch the move: {took} s of {planned} s"
    samples = [m for m in c.notes["motion"][n0:] if m["job"] == first["id"] and m["ref"]]
    worst_ref = max(off_line(m["ref"], a, b) for m in samples)
    worst_meas = max(off_line(m["platform"], a, b) for m in samples)
    assert worst_ref < 1e-7, f"the reference left the path by {worst_ref} m"
    assert worst_meas < 2e-4, f"the platform left the path by {worst_meas} m"
    moved = max(dist(m["platform"], halted[0]["platform"]) for m in halted)
    assert moved < 1e-5, f"at override 0 the platform moved {moved} m"
    assert 1e-3 < dist(halted[0]["platform"], a) and 1e-3 < dist(halted[0]["platform"], b), "halted at an end, not on the path"
    print(f"override 1 -> 0.5 -> 0 -> 1: planned {planned:.3f} s, took {took:.3f} s; reference within "
          f"{worst_ref * 1e9:.1f} nm of the line, platform within {worst_meas * 1e6:.1f} um; halted for "
          f"{halted[-1]['t'] - halted[0]['t']:.2f} s moving {moved * 1e6:.2f} um")


async def jog_for(c, v, seconds, every=0.05):
    t_end = time.monotonic() + seconds
    while time.monotonic() < t_end:
        r = await c.result("jog", {"velocity": list(v)})
        await asyncio.sleep(every)
    return r


async def rest_after(c, t0, since, timeout=2.0):
    """The first motion time after t0 from which the platform stands (< 1 mm/s for 20 ms)."""
    await asyncio.sleep(timeout)
    ms = [m for m in c.notes["motion"][since:] if m["t"] >= t0 - 0.05]
    sp = speed(ms)
    for k, (t, v) in enumerate(sp):
        if t >= t0 and all(w < 1e-3 for tt, w in sp[k:] if tt < t + 0.02):
            return t
    raise AssertionError("the platform never came to rest")


async def jogging(c, srv):
    before = (await c.result("status"))["platform"]
    n0 = len(c.notes["motion"])
    r = await jog_for(c, (0.3, 0, 0), 0.5)
    assert r["capped"] and abs(math.hypot(*r["velocity"]) - 0.25) < 1e-9, r
    # The measured platform speed (250 Hz samples) keeps to the cap, and reaches it.
    fastest = max(v for _, v in speed(c.notes["motion"][n0:]))
    assert 0.24 < fastest < 0.25 * 1.05, f"jog at 0.3 m/s asked, capped at 0.25: measured {fastest:.4f} m/s"
    print(f"jog 0.3 m/s asked: capped to 0.25, fastest measured {fastest:.4f} m/s")
    st = await c.result("status")
    assert st["state"] == "moving" and st["mode"] == "jog", st
    assert st["platform"]["x"] - before["x"] > 0.05, (before, st["platform"])
    stop = await c.result("stop")
    assert stop["state"] == "standby", stop
    # The dead-man: one jog, never renewed.
    n = len(c.notes["motion"])
    sent = time.monotonic()
    await c.result("jog", {"velocity": [-0.1, 0, 0]})
    t_rest = await rest_after(c, sent, n)
    print(f"dead-man: a jog not renewed stood {t_rest - sent:.3f} s after it was sent (dead-man 0.2 s + braking)")
    assert t_rest - sent < 0.2 + 0.15, t_rest - sent
    # A client cut off mid-jog: another one watches it stop.
    await c.result("control", {"take": False})
    b = await Client.connect(srv.url)
    await jog_for(b, (0, 0.1, 0), 0.3)
    n = len(c.notes["motion"])
    cut = time.monotonic()
    b.abort()
    t_rest = await rest_after(c, cut, n)
    print(f"client cut off mid-jog: at rest {t_rest - cut:.3f} s later")
    assert t_rest - cut < 0.2, f"motion did not stop within the dead-man time: {t_rest - cut:.3f} s"
    await c.result("control", {"take": True})
    st = await c.result("status")
    assert st["state"] == "standby", st


async def must_show():
    # A shorter override ramp than the default 0.5 s, so that 1 -> 0.5 -> 0
    # fits inside one move of the workspace's middle (~0.25 s at override 1).
    with server(extra="serve: {override_ramp: 0.2}\n") as srv:
        c = await enabled_client(srv)
        assert c.notes["state"][-1]["state"] == "standby"
        ids, _ = await queue_jobs(c)
        await check_jobs(c, ids)
        await override_during_a_move(c)
        await jogging(c, srv)
        r = await c.result("shutdown")
        assert r["state"] == "disabled", r
        assert srv.wait() == 0
        states = [s["state"] for s in c.notes["state"]]
        assert states[-1] == "disabled" and "stopping" in states, states
        modes = {s["mode"] for s in c.notes["state"] if s["state"] == "moving"}
        assert modes == {"auto", "jog"}, modes
        assert all(s["mode"] is None for s in c.notes["state"] if s["state"] != "moving"), c.notes["state"]
        assert os.path.getsize(os.path.join(srv.out, "run.csv")) > 10000
        events = [json.loads(line) for line in open(os.path.join(srv.out, "events.log"))]
        assert sum(1 for e in events if e["event"] == "done") >= 27, len(events)
        print(f"states: {' -> '.join(states[:6])} ... {states[-1]}; events.log {len(events)} lines")


async def expect(c, method, params, code, words=(), raw=None):
    r = await (c.raw(raw) if raw is not None else c.call(method, params))
    assert "error" in r, f"{method} {params or raw}: expected {code}, got {r}"
    e = r["error"]
    assert e["code"] == code, f"{method} {params or raw}: {e}"
    for w in words:
        assert w in e["message"] or w in json.dumps(e.get("data", {})), f"{w!r} not in {e}"
    print(f"  {(raw or json.dumps({'method': method, 'params': params}))[:70]:72} -> {e['code']} {e['message'][:90]}")
    return e


async def hostile():
    # A long stop ramp (0.4 s from override 0.2) keeps the group in stopping
    # while the move sent during it is judged, also on a loaded machine.
    with server(extra="serve: {stop_ramp: 2.0}\n") as srv:
        c = await Client.connect(srv.url)
        await c.result("subscribe", {"topics": ["motion", "done"], "rate": 50})
        print("hostile input, disabled:")
        await expect(c, None, None, -32700, raw="{")
        await expect(c, None, None, -32700, raw='{"jsonrpc":"2.0","id":1,"method":"override","params":{"factor":NaN}}')
        await expect(c, None, None, -32600, raw='[{"jsonrpc":"2.0","id":1,"method":"status"}]')
        await expect(c, "teleport", {}, -32601, ["teleport"])
        await expect(c, "move", {"to": "here"}, -32602, ["to"])
        await expect(c, "move", {"to": [0, 0]}, -32602, ["to"])
        await expect(c, "move", {"to": [0, 0, -0.9], "speed": 2}, -32602, ["speed"])
        await expect(c, "move", {"to": [0, 0, 1e6]}, -32602, ["to[2]"])
        await expect(c, "move", {"to": [0, 0, -0.9], "profile": "fast"}, -32602, ["profile"])
        await expect(c, "override", {"factor": 1.5}, -32602, ["factor", "1.5"])
        await expect(c, "override", {"factor": -0.1}, -32602, ["factor"])
        await expect(c, "override", {"factor": True}, -32602, ["factor"])
        await expect(c, "jog", {"velocity": [0.1, "x", 0]}, -32602, ["velocity[1]"])
        await expect(c, "pick_place", {"pick": [0, 0, -0.9]}, -32602, ["place"])
        await expect(c, "pick_place", {"pick": [0, 0, -0.9], "place": [0.01, 0, -0.9], "lift": 0}, -32602, ["lift"])
        await expect(c, "move", {"to": [0.0, 0.0, -0.9]}, 1, ["state disabled", "enable"])
        await expect(c, "jog", {"velocity": [0.1, 0, 0]}, 1, ["state disabled"])
        await expect(c, "reset", {}, 6, ["state disabled"])
        await expect(c, "home", {}, 10, ["nothing to home: every axis has an absolute encoder", "state disabled"])
        await c.result("enable")
        print("hostile input, standby:")
        await asyncio.sleep(0.2)  # the hold settled
        st0 = await c.result("status")
        await expect(c, "move", {"to": [0.0, 0.0, -0.3]}, 3, ["unreachable", "state standby"])
        await expect(c, "move", {"to": [0.6, 0.0, -0.9]}, 3, ["state standby"])
        sing = await expect(c, "move", {"to": [0.0, 0.0, -1.6]}, 3, ["state standby"])
        await expect(c, "pick_place", {"pick": [0.0, 0.0, -0.9], "place": [0.5, 0.5, -0.9]}, 3, ["pick_place refused"])
        await expect(c, "reset", {}, 6, ["state standby"])
        await expect(c, "home", {}, 10, ["nothing to home: every axis has an absolute encoder", "state standby"])
        await asyncio.sleep(0.2)
        st1 = await c.result("status")
        assert st1["state"] == "standby" and st1["queue"] == 0, st1
        assert dist(list(st0["platform"].values()), list(st1["platform"].values())) < 1e-5, f"a refused job moved the robot: {st0['platform']} -> {st1['platform']}"
        assert not c.notes.get("done"), c.notes.get("done")
        print(f"  nothing moved: platform {st1['platform']}; singular/unreachable reason: {sing['data']['reason'][:80]}")
        # Wrong state: a move while stopping (at override 0.2, so the move is
        # still under way when the stop comes and the stop ramp is short).
        await c.result("override", {"factor": 0.2})
        r = await c.result("move", {"to": [0.06, 0.0, -0.9], "profile": "jerk-limited"})
        await c.wait_note("motion", lambda m: m["job"] == r["id"])
        stop = c.send("stop")
        await asyncio.sleep(0.01)
        e = await c.error("move", {"to": [0.0, 0.0, -0.9]})
        assert e["code"] in (6,) and "state stopping" in e["message"], e
        print(f"  move while stopping -> {e['code']} {e['message']}")
        await asyncio.wait_for(stop, 10)
        d = (await wait_done(c, [r["id"]]))[r["id"]]
        assert d["outcome"] == "stopped", d
        await c.result("shutdown")
        assert srv.wait() == 0


async def contention():
    with server() as srv:
        a = await enabled_client(srv, ("state",))
        b = await Client.connect(srv.url)
        e = await b.error("move", {"to": [0.03, 0, -0.9]})
        assert e["code"] == -32002, e
        e = await b.error("enable")
        assert e["code"] == -32002, e
        print(f"B's move while A holds control -> {e['code']} {e['message']}")
        job = await a.result("move", {"to": [0.05, 0.02, -0.9], "profile": "jerk-limited"})
        r = await b.result("stop")
        assert r["state"] == "standby", r
        print(f"B's stop accepted while A holds control: {r}")
        c = await Client.connect(srv.url)
        await c.result("subscribe", {"topics": ["done"]})
        await a.close()
        await asyncio.sleep(0.2)
        r = await b.result("move", {"to": [0.0, 0.0, -0.88]})
        s = await b.result("session")
        assert s["control"], s
        await c.wait_note("done", lambda d: d["id"] == r["id"] and d["outcome"] == "reached")
        assert job["id"] < r["id"]
        e = await c.error("override", {"factor": 0.5})
        assert e["code"] == -32002 and e["data"]["holder"] == s["id"], e
        # Releasing control mid-jog stops the jog at once (not at the dead-man).
        await c.result("subscribe", {"topics": ["done", "motion"], "rate": 250})
        await jog_for(b, (0.1, 0, 0), 0.3)
        await b.result("jog", {"velocity": [0.1, 0, 0]})  # renewed: the dead-man alone would stand it >= 0.2 s later
        n = len(c.notes["motion"])
        released = time.monotonic()
        await b.result("control", {"take": False})
        t_rest = await rest_after(c, released, n)
        print(f"control released mid-jog: at rest {t_rest - released:.3f} s later")
        assert t_rest - released < 0.2, f"the jog did not stop on release: {t_rest - released:.3f} s"
        await b.result("shutdown")
        assert srv.wait() == 0


async def faults():
    with server() as srv:
        c = await enabled_client(srv)
        r = await c.result("move", {"to": [0.08, 0.0, -0.9], "profile": "jerk-limited"})
        q = await c.result("move", {"to": [0.0, 0.0, -0.9]})
        await c.wait_note("motion", lambda m: m["job"] == r["id"])
        srv.proc.stdin.write("fault 1 5530\n")  # axis 2 (node 2): EMCY 0x5530
        srv.proc.stdin.flush()
        f = await c.wait_note("fault", timeout=5)
        assert f["node"] == 2 and f["code"] == 0x5530 and f["text"], f
        await c.wait_note("state", lambda s: s["state"] == "error_stop")
        done = await wait_done(c, [r["id"], q["id"]])
        assert done[r["id"]]["outcome"] == "faulted" and done[q["id"]]["outcome"] == "faulted", done
        st = await c.result("status")
        assert st["state"] == "error_stop" and st["last_fault"]["node"] == 2, st
        e = await c.error("move", {"to": [0, 0, -0.9]})
        assert e["code"] == 5 and "state error_stop" in e["message"] and e["data"]["last_fault"]["node"] == 2, e
        e = await c.error("enable")
        assert e["code"] == 5, e
        print(f"fault: {f}")
        await asyncio.sleep(1.0)
        r = await c.result("reset")
        assert r["state"] == "disabled", r
        assert (await c.result("enable"))["state"] == "standby"
        j = await c.result("move", {"to": [0.02, 0.01, -0.89]})
        d = (await wait_done(c, [j["id"]]))[j["id"]]
        assert d["outcome"] == "reached" and d["error"] < 1e-4, d
        states = [s["state"] for s in c.notes["state"]]
        print(f"states: {' -> '.join(states)}")
        await c.result("shutdown")
        assert srv.wait() == 0


def incremental(text):
    """config/lindelta.yaml with every axis on an incremental encoder and the
    simulated sliders at power-up where IK of (0.03, -0.04, -0.90) m puts
    them (count 0, d = home_offset = 0.30 m, is elsewhere on every rail)."""
    out = []
    for line in text.splitlines(keepends=True):
        out.append(line)
        if line.startswith("    home_offset:"):
            out.append("    encoder: incremental\n")
        if line.rstrip() == "sim:":
            out.append("  start_position: [0.4812, 0.5128, 0.4855]\n")
    assert sum(1 for x in out if "encoder: incremental" in x) == 3 and any("start_position" in x for x in out)
    return "".join(out)


def homed(st):
    return [d["homed"] for d in st["drives"]]


async def homing():
    # Searches at 0.1 m/s: the sliders start 160-190 mm below their home switches.
    with server(extra="homing: {search_speed: 0.1, zero_speed: 0.01}\n", edit=incremental) as srv:
        c = await Client.connect(srv.url)
        await c.result("subscribe", {"topics": ["state", "done", "fault"]})
        st = await c.result("status")
        assert st["state"] == "disabled" and homed(st) == [False] * 3, st
        t0 = time.monotonic()
        e = await expect(c, "enable", None, 2, ["enable refused in state disabled: node 1 not homed (incremental encoder): "
                                                "call home first"])
        assert time.monotonic() - t0 < 1.0, "not_homed is the reply at once, not a timeout"
        await expect(c, "move", {"to": [0.0, 0.0, -0.9]}, 1, ["state disabled"])
        n = len(c.notes.get("state", []))
        t0 = time.monotonic()
        r = await c.result("home", timeout=60)
        took = time.monotonic() - t0
        assert r == {"state": "disabled", "homed": True}, r
        states = [s["state"] for s in c.notes["state"][n:]]
        assert states == ["homing", "disabled"], states
        st = await c.result("status")
        assert homed(st) == [True] * 3, st
        for d in st["drives"]:
            assert abs(d["position"] - 0.32) < 1e-3, f"node {d['node']} homed at {d['position']} m, its switch at 0.32 m"
        print(f"home: {took:.2f} s, states {states}, sliders at {[round(d['position'], 5) for d in st['drives']]} m")
        assert (await c.result("enable"))["state"] == "standby"
        target = [0.02, 0.01, -0.89]
        j = await c.result("move", {"to": target})
        d = (await wait_done(c, [j["id"]]))[j["id"]]
        assert d["outcome"] == "reached" and d["error"] < 1e-4, d
        print(f"after homing: move to {target} reached, {d['error'] * 1e3:.4f} mm off")
        await lose_a_reference(c, srv)
        await c.result("shutdown")
        assert srv.wait() == 0
    with server() as srv:  # absolute encoders: nothing to home
        c = await Client.connect(srv.url)
        st = await c.result("status")
        assert homed(st) == [None] * 3, st
        await expect(c, "home", {}, 10, ["nothing to home: every axis has an absolute encoder"])
        await c.result("shutdown")
        assert srv.wait() == 0


async def lose_a_reference(c, srv):
    """An encoder EMCY (0x7305, incremental sensor 1 faulty) on node 2: error_stop;
    after the reset node 2 is not homed (the others are) and enable says so.
    Then node 3 reboots: error_stop, and it is not homed either."""
    srv.proc.stdin.write("fault 1 7305\n")
    srv.proc.stdin.flush()
    await c.wait_note("state", lambda s: s["state"] == "error_stop", timeout=5)
    st = await c.result("status")
    assert homed(st) == [True, False, True], st
    await asyncio.sleep(1.0)
    assert (await c.result("reset"))["state"] == "disabled"
    e = await expect(c, "enable", None, 2, ["node 2 not homed (incremental encoder; its reference was lost): call home first"])
    st = await c.result("status")
    assert st["state"] == "disabled" and homed(st) == [True, False, True], st
    # Node 3 reboots (silent, then its boot-up 20 ms later): error_stop, and its reference is gone too.
    srv.proc.stdin.write("reboot 2\n")
    srv.proc.stdin.flush()
    await c.wait_note("state", lambda s: s["state"] == "error_stop", timeout=5)
    deadline = time.monotonic() + 2
    while homed(st) != [True, False, False] and time.monotonic() < deadline:
        await asyncio.sleep(0.02)
        st = await c.result("status")
    assert homed(st) == [True, False, False], st
    print(f"node 3 rebooted: homed {homed(st)}, last_fault {st['last_fault']['text']!r}")


async def sigterm():
    with server() as srv:
        c = await enabled_client(srv)
        r = await c.result("move", {"to": [0.08, 0.04, -0.9], "profile": "jerk-limited"})
        await c.wait_note("motion", lambda m: m["job"] == r["id"])
        srv.signal(signal.SIGTERM)
        d = await c.wait_note("done", lambda d: d["id"] == r["id"], timeout=10)
        assert d["outcome"] == "stopped", d
        assert srv.wait() == 0, srv.read_log()
        await asyncio.wait_for(c.reader, 5)  # what the server sent before it closed (srv.wait blocked the loop)
        states = [s["state"] for s in c.notes["state"]]
        assert states[-2:] == ["stopping", "disabled"], states
        events = [json.loads(line) for line in open(os.path.join(srv.out, "events.log"))]
        assert events[-1]["event"] == "exit" and events[-1]["rows"] > 100, events[-1]
        print(f"SIGTERM mid-move: {d['outcome']} at {d['at']}, states {states}, exit 0; {events[-1]}")


async def allocations():
    with server() as srv:
        c = await enabled_client(srv, rate=1000)
        j = await c.result("move", {"to": [0.03, 0.0, -0.88]})
        await wait_done(c, [j["id"]])
        await jog_for(c, (0.05, 0, 0), 0.2)
        await c.result("stop")
        await asyncio.sleep(0.3)
        srv.proc.stdin.write("allocate\n")  # one allocation on the cycle thread: the counter must see it
        srv.proc.stdin.flush()
        await asyncio.sleep(0.1)
        baseline = srv.mark()
        assert baseline >= 1, f"the counter did not see the cycle thread's allocation: {baseline}"
        print(f"cycle thread allocations before the mark (one injected): {baseline}")
        cycles0 = (await c.result("status"))["cycle"]
        flooders = [await Client.connect(srv.url) for _ in range(2)]

        async def flood(f, n):
            for _ in range(n):
                futs = [f.send("status") for _ in range(20)]
                for x in futs:
                    await x
                await f.ws.send("{not json")

        tasks = [asyncio.ensure_future(flood(f, 150)) for f in flooders]
        ids = [(await c.result("move", {"to": list(t)}))["id"] for t in TARGETS[:8]]
        await c.result("pick_place", {"pick": [0.04, -0.03, -0.9], "place": [-0.04, 0.03, -0.88], "payload": 0.3})
        await c.result("override", {"factor": 0.7})
        await wait_done(c, ids)
        await c.result("override", {"factor": 1})
        await asyncio.sleep(0.5)
        await jog_for(c, (0, 0.05, 0), 0.3)
        await c.result("stop")
        await asyncio.gather(*tasks)
        cycles1 = (await c.result("status"))["cycle"]
        await c.result("shutdown")
        assert srv.wait() == 0
        line = [l for l in srv.rest.splitlines() if l.startswith("cycle allocations")][0]
        n = int(line.split(":")[1].split()[0])
        print(f"{line}; {cycles1 - cycles0} cycles with 2 clients flooding status (6000 calls, 300 malformed), "
              f"one subscribed to motion at 1 kHz, 9 jobs, override, jog")
        assert n == 0, line


async def soak():
    extra = "serve:\n  record_file_mb: 2\n  record_files: 3\n"
    with server("--no-pace", extra=extra) as srv:
        c = await enabled_client(srv, ("state", "done", "fault"))
        rss, t0 = [], time.monotonic()
        jobs, k = [], 0
        cycles0 = now = (await c.result("status"))["cycle"]
        # --soak-cycles N: until the controller has run N cycles (28.8e6 = 8 h at 1 kHz); else --soak-seconds of wall time.
        while (now - cycles0 < ARGS.soak_cycles) if ARGS.soak_cycles else (time.monotonic() - t0 < ARGS.soak_seconds):
            while len(jobs) - len(c.notes.get("done", [])) < 6:
                t = TARGETS[k % len(TARGETS)]
                jobs.append((await c.result("move" if k % 5 else "pick_place",
                                            {"to": list(t)} if k % 5 else
                                            {"pick": [0.04, -0.03, -0.9], "place": list(t), "payload": 0.2}))["id"])
                k += 1
            rss.append(srv.rss_kb())
            await asyncio.sleep(0.2)
            if ARGS.soak_cycles:
                now = (await c.result("status"))["cycle"]
        await wait_done(c, jobs)
        st = await c.result("status")
        await c.result("shutdown")
        assert srv.wait() == 0
        done = c.notes["done"]
        assert all(d["outcome"] == "reached" for d in done), [d for d in done if d["outcome"] != "reached"][:3]
        cycles = st["cycle"] - cycles0
        files = sorted(f for f in os.listdir(srv.out) if f.startswith("run"))
        sizes = [os.path.getsize(os.path.join(srv.out, f)) for f in files]
        events = [json.loads(line) for line in open(os.path.join(srv.out, "events.log"))]
        exitev = events[-1]
        q = len(rss) // 4
        early, late = max(rss[q:2 * q]), max(rss[-q:])
        e = max(1, len(rss) // 8)
        print("soak: RSS max per eighth of the run [kB]:", [max(rss[k * e:(k + 1) * e] or rss[-1:]) for k in range(8)])
        print(f"soak: {cycles} cycles = {cycles / 1000 / 60:.1f} min at 1 kHz in {time.monotonic() - t0:.0f} s; {len(done)} jobs "
              f"reached; RSS {rss[0]} -> {early} (2nd quarter max) -> {late} kB (last quarter max); record {files} "
              f"{sizes} bytes, {exitev['rotations']} rotations, {exitev['rows']} rows, {exitev['rows_dropped']} dropped")
        assert files == ["run.1.csv", "run.2.csv", "run.csv"], files
        assert max(sizes) < 2 * 1048576 + 4096
        assert exitev["rotations"] >= 3 and exitev["rows_dropped"] == 0, exitev
        assert late - early < 2048, f"memory grew {late - early} kB from the 2nd to the last quarter"


async def program():
    """lindelta_ctrl serve itself, paced, on its default address."""
    with CellServer(ARGS.ctrl, ARGS.source, "--bus", "sim", "--no-realtime", listen=None) as srv:
        assert srv.port == 7470, srv.port
        c = await enabled_client(srv, ("state", "done"))
        t0 = time.monotonic()
        m = await c.result("move", {"to": [0.04, 0.02, -0.9]})
        p = await c.result("pick_place", {"pick": [0.03, -0.02, -0.9], "place": [-0.03, 0.02, -0.88], "payload": 0.2})
        done = await wait_done(c, [m["id"], p["id"]])
        took = time.monotonic() - t0
        assert all(d["outcome"] == "reached" and d["error"] < 1e-4 for d in done.values()), done
        planned = m["duration"] + p["duration"]
        assert took > planned, f"not paced in real time: {took:.3f} s for {planned:.3f} s planned"
        # Paced: about 1 kHz on the controller's clock (an unpaced loop runs
        # ~25 kHz here; without SCHED_FIFO on a loaded machine periods are lost).
        st0 = await c.result("status")
        await asyncio.sleep(1.0)
        st1 = await c.result("status")
        rate = (st1["cycle"] - st0["cycle"]) / (st1["t"] - st0["t"])
        assert 600 < rate < 1050, f"{rate} cycles/s at a 1 kHz cycle"
        r = await c.result("disable")
        assert r["state"] == "disabled", r
        srv.signal(signal.SIGTERM)
        assert srv.wait() == 0, srv.read_log()
        print(f"lindelta_ctrl serve on 127.0.0.1:7470: 2 jobs reached in {took:.3f} s wall ({planned:.3f} s planned), "
              f"{rate:.0f} cycles/s, SIGTERM -> exit 0")
    # Beyond loopback without a token: refused at start, one line, exit status 2.
    d = tempfile.mkdtemp(prefix="cell-test-")
    r = subprocess.run([ARGS.ctrl, "serve", "--config", os.path.join(ARGS.source, "config", "lindelta.yaml"),
                        "--out", os.path.join(d, "out"), "--listen", "0.0.0.0:0"], capture_output=True, text=True,
                       timeout=20)
    assert r.returncode == 2 and "token" in r.stderr and len(r.stderr.strip().splitlines()) == 1, (r.returncode, r.stderr)
    print(f"--listen 0.0.0.0:0 without --token-file -> exit {r.returncode}: {r.stderr.strip()}")
    # A port in use: exit 2, one line naming the address, no record folder left behind.
    import socket
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        out = os.path.join(d, "in-use")
        r = subprocess.run([ARGS.ctrl, "serve", "--config", os.path.join(ARGS.source, "config", "lindelta.yaml"),
                            "--out", out, "--listen", f"127.0.0.1:{port}"], capture_output=True, text=True, timeout=20)
    assert r.returncode == 2 and f"127.0.0.1:{port}" in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert not os.path.exists(out), os.listdir(out)
    print(f"port in use -> exit {r.returncode}: {r.stderr.strip()}; nothing written")


CASES = {"program": program, "must_show": must_show, "hostile": hostile, "contention": contention, "faults": faults, "signal": sigterm,
         "homing": homing,
         "allocations": allocations, "soak": soak}

if __name__ == "__main__":
    p = argparse.ArgumentParser()
    p.add_argument("--server", required=True)
    p.add_argument("--ctrl")
    p.add_argument("--source", required=True)
    p.add_argument("--case", required=True, choices=sorted(CASES))
    p.add_argument("--soak-seconds", type=float, default=10)
    p.add_argument("--soak-cycles", type=int, default=0)
    ARGS = p.parse_args()
    asyncio.run(CASES[ARGS.case]())
    print(f"cell_client.{ARGS.case}: 1 passed, 0 failed")
