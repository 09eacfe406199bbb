#!/usr/bin/env python3
"""Loopback figures of the serve layer, against tests/serve/serve_test_server:
request -> reply latency (p50/p99/max) with one client and with 4 clients
flooding `status`, notifications per second delivered to N clients
subscribed to `motion` at 250 Hz, and the server's CPU over each phase.
  bench/serve/serve_bench.py build/tests/serve/serve_test_server [--clients 4] [--seconds 10]
The client is Python (websockets): its own time is in the latency figures."""
import argparse
import asyncio
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "serve"))
from serve_client import Rpc, TestServer, cpu_seconds, percentiles  # noqa: E402


def us(xs):
    p50, p99, mx = percentiles(xs)
    return f"p50 {p50 * 1e6:.0f} us, p99 {p99 * 1e6:.0f} us, max {mx * 1e6:.0f} us"


async def latency(url, n, method="status"):
    rpc = await Rpc.connect(url)
    for _ in range(200):  # warm-up
        await rpc.call(method)
    lat = []
    for _ in range(n):
        t = time.perf_counter()
        await rpc.call(method)
        lat.append(time.perf_counter() - t)
    await rpc.close()
    return lat


async def flood(url, stop):
    rpc = await Rpc.connect(url)
    count = 0
    while not stop.is_set():
        await rpc.call("status")
        count += 1
    await rpc.close()
    return count


async def subscriber(url, seconds, rate):
    rpc = await Rpc.connect(url)
    await rpc.result("subscribe", {"topics": ["motion"], "rate": rate})
    arrivals = []
    t0 = time.monotonic()
    while time.monotonic() - t0 < seconds:
        await rpc.ws.recv()
        arrivals.append(time.monotonic())
    await rpc.close()
    return arrivals


async def main(a):
    with TestServer(a.server, "--publish-hz", a.publish_hz, "--threads", a.threads) as srv:
        pid = srv.proc.pid
        c0, w0 = cpu_seconds(pid), time.monotonic()
        await asyncio.sleep(a.seconds / 2)
        print(f"server CPU, publishing at {a.publish_hz} Hz, no client: {100 * (cpu_seconds(pid) - c0) / (time.monotonic() - w0):.1f} % of a core")

        lat = await latency(srv.url, a.calls)
        print(f"request -> reply (status), one client, {a.calls} calls: {us(lat)}")

        stop = asyncio.Event()
        floods = [asyncio.create_task(flood(srv.url, stop)) for _ in range(a.clients)]
        await asyncio.sleep(0.5)
        lat = await latency(srv.url, a.calls)
        stop.set()
        n = sum(await asyncio.gather(*floods))
        print(f"request -> reply (status) beside {a.clients} clients flooding status ({n} calls): {us(lat)}")

        c0, w0 = cpu_seconds(pid), time.monotonic()
        runs = await asyncio.gather(*(subscriber(srv.url, a.seconds, 250) for _ in range(a.clients)))
        cpu = 100 * (cpu_seconds(pid) - c0) / (time.monotonic() - w0)
        rates = [(len(r) - 1) / (r[-1] - r[0]) for r in runs]
        gaps = [b - x for r in runs for x, b in zip(r, r[1:])]
        print(f"motion at 250 Hz to {a.clients} clients (published at {a.publish_hz} Hz), {a.seconds} s: "
              f"{min(rates):.1f}-{max(rates):.1f} notifications/s per client, {sum(rates):.0f}/s in all; "
              f"inter-arrival {us(gaps)}; server CPU {cpu:.1f} % of a core")


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("server")
    ap.add_argument("--clients", type=int, default=4)
    ap.add_argument("--seconds", type=float, default=10)
    ap.add_argument("--calls", type=int, default=5000)
    ap.add_argument("--publish-hz", type=float, default=1000)
    ap.add_argument("--threads", type=int, default=1)
    asyncio.run(main(ap.parse_args()))
