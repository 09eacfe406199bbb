"""Loopback figures of lindelta_ctrl serve (--bus sim, paced at 1 kHz), from an
independent client in one Python process (its own time is in the figures):

  request -> reply          `status`, one client, N calls one at a time
  request -> first motion   `move` on an idle queue: the client's send time to
                            the job's start in the cycle (t_start of `done`,
                            the controller's CLOCK_MONOTONIC, the same clock)
  notifications per second  `motion` subscribed at 250 Hz by one client
  cycle wake-up latency     the cycle's own (status.latency_us) over a quiet
                            window, and over the same window with two clients
                            flooding `status`; each in a fresh server

    python3 bench/serve/cell_bench.py --server build/tests/cell/cell_test_server --source .
"""
import argparse
import asyncio
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "cell"))
from cell_client import CellServer, Client, percentiles  # noqa: E402


def ms(xs):
    p50, p99, mx = percentiles(xs)
    return f"p50 {p50 * 1e3:.3f} ms, p99 {p99 * 1e3:.3f} ms, max {mx * 1e3:.3f} ms (n {len(xs)})"


async def replies(c, n):
    out = []
    for _ in range(n):
        r = await c.call("status")
        out.append(r["_at"] - r["_sent"])
    return out


async def first_motion(c, n):
    out = []
    points = [[0.04, 0.0, -0.88], [-0.04, 0.0, -0.88]]
    for k in range(n):
        sent = time.monotonic()
        r = await c.result("move", {"to": points[k % 2]})
        d = await c.wait_note("done", lambda d: d["id"] == r["id"], timeout=10)
        out.append(d["t_start"] - sent)
    return out


async def rate(c, seconds):
    await c.result("subscribe", {"topics": ["motion"], "rate": 250})
    await asyncio.sleep(1)
    n0, t0 = len(c.notes.get("motion", [])), time.monotonic()
    await asyncio.sleep(seconds)
    n1, t1 = len(c.notes["motion"]), time.monotonic()
    arrivals = [m["_at"] for m in c.notes["motion"][n0:n1]]
    gaps = [b - a for a, b in zip(arrivals, arrivals[1:])]
    return (n1 - n0) / (t1 - t0), gaps


async def wakeups(args, flood):
    with CellServer(args.server, args.source) as srv:
        c = await Client.connect(srv.url)
        await c.result("enable")
        calls = 0
        stop = False

        async def flooder():
            nonlocal calls
            f = await Client.connect(srv.url)
            while not stop:
                futs = [f.send("status") for _ in range(16)]
                for x in futs:
                    await x
                calls += 16

        tasks = [asyncio.ensure_future(flooder()) for _ in range(2 if flood else 0)]
        await asyncio.sleep(args.seconds)
        st = await c.result("status")
        stop = True
        for t in tasks:
            await t
        await c.result("shutdown")
        srv.wait()
        return st["latency_us"], calls


async def main(args):
    with CellServer(args.server, args.source) as srv:
        c = await Client.connect(srv.url)
        await c.result("subscribe", {"topics": ["done"]})
        await c.result("enable")
        print("request -> reply (status):", ms(await replies(c, args.calls)))
        print("request -> first cycle of motion (move, idle queue):", ms(await first_motion(c, args.moves)))
        r, gaps = await rate(c, args.seconds)
        print(f"motion at 250 Hz: {r:.1f} notifications/s; inter-arrival {ms(gaps)}")
        await c.result("shutdown")
        srv.wait()
    for flood in (False, True):
        lat, calls = await wakeups(args, flood)
        what = f"two clients flooding status ({calls} calls, {calls / args.seconds:.0f}/s)" if flood else "no client load"
        print(f"cycle wake-up latency, {what}: p50 {lat['p50']:.0f} us, p99 {lat['p99']:.0f} us, max {lat['max']:.0f} us "
              f"over {lat['count']} cycles")


if __name__ == "__main__":
    p = argparse.ArgumentParser()
    p.add_argument("--server", required=True)
    p.add_argument("--source", required=True)
    p.add_argument("--calls", type=int, default=2000)
    p.add_argument("--moves", type=int, default=100)
    p.add_argument("--seconds", type=float, default=10)
    asyncio.run(main(p.parse_args()))
