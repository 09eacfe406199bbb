#!/usr/bin/env python3
"""The serve layer driven over loopback by an independent client (Python
`websockets`): every JSON-RPC error case, hostile clients, the connection
limit, tokens, control and the static files. One --case per ctest test; each
starts its own serve_test_server. Prints "N passed, N failed"."""
import argparse
import asyncio
import json
import os
import random
import shutil
import socket
import subprocess
import sys
import tempfile
import time

import websockets

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from serve_client import Rpc, TestServer, frame, http_get, raw_ws  # noqa: E402

CASES = {}
ARGS = None


def case(fn):
    CASES[fn.__name__] = fn
    return fn


def check(cond, what):
    if not cond:
        raise AssertionError(what)
    print(f"  ok: {what}")


async def raw_reply(ws, text):
    await ws.send(text)
    return json.loads(await asyncio.wait_for(ws.recv(), 10))


async def events_of(url):
    rpc = await Rpc.connect(url)
    ev = await rpc.result("events")
    stats = await rpc.result("stats")
    await rpc.close()
    return ev, stats


async def wait_for_event(url, pred, seconds):
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        ev, stats = await events_of(url)
        if any(pred(e) for e in ev):
            return ev, stats
        await asyncio.sleep(0.05)
    ev, stats = await events_of(url)
    raise AssertionError(f"no such event within {seconds} s: {ev} {stats}")


@case
async def jsonrpc():
    with TestServer(ARGS.server) as srv:
        ws = await websockets.connect(srv.url)
        cases = [
            ("{", -32700), ('{"jsonrpc":"2.0","method":"echo","id":1', -32700), ("nul", -32700),
            ('{"jsonrpc":"2.0","method":"add","id":1,"params":{"a":NaN,"b":1}}', -32700),
            ('{"jsonrpc":"2.0","method":"add","id":1,"params":{"a":Infinity,"b":1}}', -32700),
            ('{"jsonrpc":"2.0","method":"add","id":1,"params":{"a":1e999,"b":1}}', -32700),
            ("[" * 40 + "]" * 40, -32700),
            ("[]", -32600), ('[{"jsonrpc":"2.0","method":"echo","id":1}]', -32600), ("42", -32600), ('"x"', -32600),
            ('{"method":"echo","id":1}', -32600), ('{"jsonrpc":"1.0","method":"echo","id":1}', -32600),
            ('{"jsonrpc":2.0,"method":"echo","id":1}', -32600), ('{"jsonrpc":"2.0","method":7,"id":1}', -32600),
            ('{"jsonrpc":"2.0","id":1}', -32600), ('{"jsonrpc":"2.0","method":"echo","id":[1]}', -32600),
            ('{"jsonrpc":"2.0","method":"echo","id":1,"params":3}', -32600),
            ('{"jsonrpc":"2.0","method":"nope","id":1}', -32601), ('{"jsonrpc":"2.0","method":"rpc.discover","id":1}', -32601),
            ('{"jsonrpc":"2.0","method":"add","id":1,"params":[1,2]}', -32602),
            ('{"jsonrpc":"2.0","method":"add","id":1,"params":{"a":1}}', -32602),
            ('{"jsonrpc":"2.0","method":"add","id":1,"params":{"a":"1","b":2}}', -32602),
            ('{"jsonrpc":"2.0","method":"add","id":1,"params":{"a":1,"b":2,"c":3}}', -32602),
            ('{"jsonrpc":"2.0","method":"add","id":1,"params":{"a":true,"b":2}}', -32602),
            ('{"jsonrpc":"2.0","method":"add","id":1,"params":{"a":null,"b":2}}', -32602),
            ('{"jsonrpc":"2.0","method":"fail","id":1,"params":{"code":0}}', -32602),
            ('{"jsonrpc":"2.0","method":"crash","id":1}', -32603), ('{"jsonrpc":"2.0","method":"noreply","id":1}', -32603),
            ('{"jsonrpc":"2.0","method":"badreply","id":1}', -32603),
            ('{"jsonrpc":"2.0","method":"subscribe","id":1,"params":{"topics":["wind"]}}', -32602),
            ('{"jsonrpc":"2.0","method":"subscribe","id":1,"params":{"topics":"motion"}}', -32602),
            ('{"jsonrpc":"2.0","method":"subscribe","id":1,"params":{"topics":["motion"],"rate":-5}}', -32602),
            ('{"jsonrpc":"2.0","method":"control","id":1,"params":{"take":1}}', -32602),
        ]
        for text, code in cases:
            r = await raw_reply(ws, text)
            check(r.get("error", {}).get("code") == code and "message" in r["error"], f"{text[:60]} -> {code} ({r['error']['message'][:70]})")
        bad = {"v": [0.1, 2, 0], "i": 3, "o": {"k": 0.5}, "list": []}
        for params, name in [({**bad}, "v[1]"), ({**bad, "v": [0, 0], "i": 3}, "v"), ({**bad, "v": [0, 0, 0], "i": 3.5}, "i"),
                             ({**bad, "v": [0, 0, 0], "o": {"k": "x"}}, "o.k"), ({**bad, "v": [0, 0, 0], "n": 2}, "n"),
                             ({**bad, "v": [0, 0, 0], "list": [1, "2"]}, "list[1]"), ({**bad, "v": [0, 0, 0], "b": "true"}, "b")]:
            r = await raw_reply(ws, json.dumps({"jsonrpc": "2.0", "method": "typed", "id": 5, "params": params}))
            check(r["error"]["code"] == -32602 and r["error"]["data"]["param"] == name, f"typed: bad {name} -> -32602 naming it: {r['error']['message']}")
        r = await raw_reply(ws, json.dumps({"jsonrpc": "2.0", "method": "typed", "id": "s", "params": {**bad, "v": [0, 1, -1]}}))
        check(r["id"] == "s" and r["result"]["v"] == [0, 1, -1] and r["result"]["n"] == 0.5, "typed: valid params, defaults applied")
        r = await raw_reply(ws, '{"jsonrpc":"2.0","method":"fail","id":null,"params":{"code":42}}')
        check(r["id"] is None and r["error"] == {"code": 42, "message": "failed as asked", "data": {"asked": 42}}, "application error: positive code, data, id null kept")
        r = await raw_reply(ws, '{"jsonrpc":"2.0","method":"echo","id":2,"params":{"a":"\\u00e9"}}')
        check(r == {"jsonrpc": "2.0", "id": 2, "result": {"a": "\u00e9"}}, "echo: an exact JSON-RPC 2.0 reply")
        for n in ['{"jsonrpc":"2.0","method":"echo"}', '{"jsonrpc":"2.0","method":"nope"}', '{"jsonrpc":"2.0","method":"crash"}',
                  '{"jsonrpc":"2.0","method":"add","params":{"a":"x"}}', '{"jsonrpc":"2.0","method":"noreply"}']:
            await ws.send(n)
        r = await raw_reply(ws, '{"jsonrpc":"2.0","method":"echo","id":99}')
        check(r["id"] == 99, "notifications (even failing ones) get no reply: the next message is the request's")
        r = await raw_reply(ws, b'{"jsonrpc":"2.0","method":"echo","id":3}')
        check(r["error"]["code"] == -32600 and "binary" in r["error"]["message"], "a binary message -> -32600")
        await ws.send('{"jsonrpc":"2.0","method":"echo","id":4,"params":{"s":"' + "x" * 70000 + '"}}')
        try:
            await asyncio.wait_for(ws.recv(), 10)
            check(False, "a message over 64 KiB closes the connection")
        except websockets.ConnectionClosed as e:
            check(e.code == 1009, f"a message over 64 KiB closes the connection with 1009 (got {e.code})")
        rpc = await Rpc.connect(srv.url)
        check(await rpc.result("add", {"a": 1.5, "b": 2}) == 3.5, "the server still answers")
        await rpc.close()


def malformed(rng):
    valid = '{"jsonrpc":"2.0","method":"echo","id":%d,"params":{"a":[1,2,3]}}' % rng.randrange(1000)
    kind = rng.randrange(4)
    if kind == 0:
        return valid[: rng.randrange(len(valid))]  # a strict prefix is never valid JSON
    if kind == 1:
        return "".join(chr(rng.randrange(32, 127)) for _ in range(rng.randrange(1, 60)))
    if kind == 2:
        return json.dumps(rng.choice([[], {}, 1, "x", None, True, {"jsonrpc": "2.0"}, {"jsonrpc": "2.0", "method": 1},
                                      {"jsonrpc": "2.0", "method": "echo", "id": {}}]))
    return valid.replace(":", rng.choice([",", "::", ""]), 1)


@case
async def malformed_flood():
    with TestServer(ARGS.server) as srv:
        rng = random.Random(21)
        msgs = [malformed(rng) for _ in range(10000)]
        flood = await websockets.connect(srv.url)
        other = await Rpc.connect(srv.url)
        t0 = time.monotonic()

        async def send_all():
            for m in msgs:
                await flood.send(m)

        sender = asyncio.create_task(send_all())
        codes = {}
        slowest = 0.0
        for k in range(len(msgs)):
            r = json.loads(await asyncio.wait_for(flood.recv(), 20))
            codes[r["error"]["code"]] = codes.get(r["error"]["code"], 0) + 1
            if k % 500 == 0:
                t = time.monotonic()
                await other.result("echo", {"k": k})
                slowest = max(slowest, time.monotonic() - t)
        await sender
        check(sum(codes.values()) == 10000 and set(codes) <= {-32700, -32600}, f"10^4 malformed messages: 10^4 error replies {codes} in {time.monotonic() - t0:.2f} s")
        check(slowest < 1.0, f"another client's calls answered meanwhile (slowest {slowest * 1000:.1f} ms)")
        closed = 0
        bad_frames = [frame("{}", mask=False), frame("{}", opcode=3), frame("{}", rsv=4), frame(b"\xff\xfe", opcode=1),
                      frame("x" * 200, opcode=9), frame("{}", opcode=0), b"\x81\xff" + b"\x40" + b"\x00" * 7 + b"mask"]  # the last: a 2^62-byte message
        for k in range(200):
            s, status = raw_ws(srv.host, srv.port)
            s.sendall(bad_frames[k % len(bad_frames)])
            s.settimeout(5)
            try:
                while s.recv(4096):
                    pass
                closed += 1
            except ConnectionResetError:
                closed += 1
            except socket.timeout:
                print(f"  not closed within 5 s: frame {k % len(bad_frames)}")
            s.close()
        check(closed == 200, f"200 connections with a broken WebSocket frame, each closed by the server ({closed})")
        check(await other.result("add", {"a": 1, "b": 1}) == 2, "the server still answers")
        await other.close()
        await flood.close()


@case
async def request_flood():
    with TestServer(ARGS.server) as srv:
        ws = await websockets.connect(srv.url, max_size=None)
        n = 10000
        t0 = time.monotonic()

        async def send_all():
            for k in range(n):
                await ws.send('{"jsonrpc":"2.0","method":"echo","id":%d,"params":{"k":%d}}' % (k, k))

        sender = asyncio.create_task(send_all())
        seen = set()
        for _ in range(n):
            r = json.loads(await asyncio.wait_for(ws.recv(), 20))
            assert r["result"]["k"] == r["id"], r
            seen.add(r["id"])
        await sender
        dt = time.monotonic() - t0
        check(seen == set(range(n)), f"{n} pipelined requests: every one answered once, {n / dt:.0f} calls/s")
        for k in range(100):
            await ws.send('{"jsonrpc":"2.0","method":"slow","id":%d,"params":{"ms":300}}' % k)
        results = [json.loads(await asyncio.wait_for(ws.recv(), 10)) for _ in range(100)]
        ok = sum(1 for r in results if r.get("result") is True)
        busy = [r for r in results if r.get("error", {}).get("code") == -32003]
        check(ok == 64 and len(busy) == 36, f"100 slow calls at once: 64 answered later, 36 refused -32003 ({ok}, {len(busy)})")
        await ws.close()


@case
async def slow_reader():
    with TestServer(ARGS.server, "--publish-hz", 1000, "--stall-ms", 1500, "--send-buffer", 16384) as srv:
        stuck, status = raw_ws(srv.host, srv.port, rcvbuf=4096)
        check(status == 101, "a client that will never read connects")
        stuck.sendall(frame('{"jsonrpc":"2.0","method":"subscribe","id":1,"params":{"topics":["motion","state"]}}'))
        good = await Rpc.connect(srv.url)
        await good.result("subscribe", {"topics": ["motion"], "rate": 250})
        t0 = time.monotonic()
        lat = []
        while time.monotonic() - t0 < 4.0:
            t = time.monotonic()
            await good.result("echo", {})
            lat.append(time.monotonic() - t)
            await asyncio.sleep(0.01)
        # The rate as the client gets it (arrival times): a publisher starved by
        # a loaded machine falls behind its own timestamps, the server's limit is in real time.
        samples = [n for n in good.notes if n["method"] == "motion"]
        span = samples[-1]["_at"] - samples[0]["_at"]
        rate = (len(samples) - 1) / span
        published = (samples[-1]["params"]["seq"] - samples[0]["params"]["seq"]) / span  # what the server had to give
        check(0.85 * min(250, published) <= rate <= 1.08 * 250,
              f"the reading client gets motion at {rate:.1f} Hz (asked 250, published {published:.0f} Hz) beside one that never reads")
        check(max(lat) < 0.2, f"and its calls are answered (max {max(lat) * 1000:.1f} ms over {len(lat)} calls)")
        ev, stats = await wait_for_event(srv.url, lambda e: e.get("disconnect") == 1, 8)  # the stuck client is 1
        check(stats["dropped"] > 0 and stats["disconnected_slow"] == 1,
              f"the one that never reads lost samples ({stats['dropped']} dropped, counted) and was disconnected")
        stuck.close()
        await good.close()


@case
async def events_overflow():
    with TestServer(ARGS.server, "--max-bytes", 262144, "--stall-ms", 60000, "--send-buffer", 16384) as srv:
        stuck, _ = raw_ws(srv.host, srv.port, rcvbuf=4096)
        stuck.sendall(frame('{"jsonrpc":"2.0","method":"subscribe","id":1,"params":{"topics":["state"]}}'))
        good = await Rpc.connect(srv.url)
        await good.result("subscribe", {"topics": ["state"]})
        for _ in range(20):  # 20 x 150 x 1 kB: far more than the stuck client's queue and socket hold
            await good.result("emit", {"count": 150, "pad": 1000})
        seqs = [n["params"]["seq"] for n in good.notes if n["method"] == "state"]
        check(seqs == list(range(150)) * 20, f"the reading client got all {len(seqs)} state notifications in order")
        ev, stats = await wait_for_event(srv.url, lambda e: e.get("disconnect") == 1, 5)  # the stuck client is 1
        check(stats["disconnected_slow"] == 1 and stats["dropped"] == 0,
              "the stuck one was disconnected, not given a state stream with holes (0 dropped)")
        stuck.settimeout(5)
        try:
            while stuck.recv(65536):
                pass
            check(True, "its socket was closed by the server")
        except ConnectionResetError:
            check(True, "its socket was reset by the server")
        await good.close()


@case
async def half_open():
    with TestServer(ARGS.server, "--idle-ms", 1000) as srv:
        silent, status = raw_ws(srv.host, srv.port)  # then neither reads nor writes: a peer that vanished
        t0 = time.monotonic()
        check(status == 101, "a client connects, then goes silent")
        ev, _ = await wait_for_event(srv.url, lambda e: e.get("disconnect") == 1, 5)  # the first client is 1
        dt = time.monotonic() - t0
        check(0.9 <= dt <= 3.0, f"the server pinged it and closed it {dt:.2f} s later (idle timeout 1 s)")
        alive = await Rpc.connect(srv.url)  # answers the server's pings: kept
        await asyncio.sleep(2.5)
        check(await alive.result("echo", {"x": 1}) == {"x": 1}, "a client that answers pings stays connected past the timeout")
        await alive.close()
        silent.close()


@case
async def connection_limit():
    with TestServer(ARGS.server, "--max-connections", 4) as srv:
        clients = [await Rpc.connect(srv.url) for _ in range(4)]
        try:
            await websockets.connect(srv.url)
            check(False, "a fifth connection is refused")
        except websockets.InvalidStatusCode as e:
            check(e.status_code == 503, f"a fifth connection is refused with HTTP {e.status_code}")
        status, _, _ = http_get(srv.host, srv.port, "/")
        check(status == 503, "so is a fifth HTTP request")
        await clients.pop().close()
        for _ in range(50):
            try:
                clients.append(await Rpc.connect(srv.url))
                break
            except websockets.InvalidStatusCode:
                await asyncio.sleep(0.05)
        stats = await clients[-1].result("stats")
        check(stats["sessions"] == 4 and stats["refused_limit"] == 2, f"after one left another gets in ({stats})")
        for c in clients:
            await c.close()


@case
async def several_clients():
    # A long idle timeout: on a loaded machine one Python process serving 8
    # clients can fall seconds behind, and the half-open case tests the timeout.
    with TestServer(ARGS.server, "--publish-hz", 250, "--threads", 2, "--idle-ms", 60000) as srv:
        async def client(k):
            rpc = await Rpc.connect(srv.url, ping_interval=None)
            await rpc.result("subscribe", {"topics": ["motion"], "rate": 50})
            t0 = time.monotonic()
            for j in range(200):
                assert await rpc.result("add", {"a": k, "b": j * 1000}) == k + j * 1000
            await asyncio.sleep(max(0.0, 2.0 - (time.monotonic() - t0)))
            samples = [n["_at"] for n in rpc.notes if n["method"] == "motion"]
            await rpc.close()
            return (len(samples) - 1) / (samples[-1] - samples[0])

        rates = await asyncio.gather(*(client(k) for k in range(8)))
        check(all(46 <= r <= 54 for r in rates), "8 clients at once on 2 server threads, 200 calls each answered with their "
              f"own values, motion at {min(rates):.1f}-{max(rates):.1f} Hz (asked 50)")


def make_token(folder, mode=0o600, text="lindelta-test-token-0123456789"):
    path = os.path.join(folder, f"token{mode:o}")
    with open(path, "w") as f:
        f.write(text + "\n")
    os.chmod(path, mode)
    return path


@case
async def token():
    """On 192.0.2.1, a non-loopback address, inside a network namespace of its own."""
    if not ARGS.in_netns:
        rc = subprocess.run(["unshare", "--net", sys.executable, *sys.argv, "--in-netns"]).returncode
        check(rc == 0, "the token cases in their own network namespace")
        return
    subprocess.run(["ip", "link", "set", "lo", "up"], check=True)
    subprocess.run(["ip", "addr", "add", "192.0.2.1/32", "dev", "lo"], check=True)
    tmp = tempfile.mkdtemp()
    good = make_token(tmp)
    p = subprocess.run([ARGS.server, "--listen", "192.0.2.1:0"], capture_output=True, text=True, timeout=10)
    check(p.returncode == 2 and "not a loopback address" in p.stderr and p.stderr.count("\n") == 1,
          f"no token file on 192.0.2.1: refused to start, status 2: {p.stderr.strip()}")
    p = subprocess.run([ARGS.server, "--listen", "192.0.2.1:0", "--token-file", make_token(tmp, 0o644)], capture_output=True, text=True, timeout=10)
    check(p.returncode == 2 and "readable by others" in p.stderr, f"a token file others can read: {p.stderr.strip()}")
    bearer = "Authorization: Bearer lindelta-test-token-0123456789"
    with TestServer(ARGS.server, "--token-file", good, listen="192.0.2.1:0") as srv:
        for headers, path, what in [((), "/rpc", "without a token"), (("Authorization: Bearer wrong-token-0000000000",), "/rpc", "with a wrong token"),
                                    ((), "/rpc?token=wrong-token-0000000000", "with a wrong ?token="),
                                    (("Authorization: Basic bGluZGVsdGE=",), "/rpc", "with a Basic header")]:
            s, status = raw_ws(srv.host, srv.port, path=path, headers=headers)
            s.close()
            check(status == 401, f"{what}: HTTP {status}")
        a = await Rpc.connect(srv.url, extra_headers={"Authorization": "Bearer lindelta-test-token-0123456789"})
        check("result" in await a.call("move", {"to": [0, 0, -0.5]}), "with the right token (header): move accepted")
        b = await Rpc.connect(srv.url + "?token=lindelta-test-token-0123456789")
        check((await b.call("stop"))["result"] == {}, "with the right ?token= (a browser): stop accepted")
        stats = await b.result("stats")
        check(stats["refused_auth"] == 4, f"4 handshakes refused and counted ({stats['refused_auth']})")
        await a.close()
        await b.close()
    with TestServer(ARGS.server, "--token-file", good, "--read-only", listen="192.0.2.1:0") as srv:
        ro = await Rpc.connect(srv.url)
        check((await ro.result("status"))["state"] == "standby", "read-only allowed, no token: status answers")
        check((await ro.result("subscribe", {"topics": ["state"]}))["topics"] == ["state"], "and subscribe")
        check((await ro.result("session"))["read_only"] is True, "the session says read-only")
        for m, params in [("move", {"to": [0, 0, -0.5]}), ("stop", None), ("control", {"take": True}), ("jog", {})]:
            r = await ro.call(m, params)
            check(r["error"]["code"] == -32001, f"read-only: {m} -> -32001 ({r['error']['message']})")
        s, status = raw_ws(srv.host, srv.port, headers=(bearer.replace("0123", "9999"),))
        s.close()
        check(status == 401, "read-only allowed, but a wrong token is still refused (401)")
        rw = await Rpc.connect(srv.url, extra_headers={"Authorization": "Bearer lindelta-test-token-0123456789"})
        check("result" in await rw.call("move", {"to": [0, 0, -0.5]}), "the right token still moves")
        await ro.close()
        await rw.close()
    shutil.rmtree(tmp)


@case
async def control():
    with TestServer(ARGS.server) as srv:
        a = await Rpc.connect(srv.url)
        b = await Rpc.connect(srv.url)
        ida = (await a.result("session"))["id"]
        idb = (await b.result("session"))["id"]
        check((await b.result("jog", {})) == {} and (await b.result("session"))["control"], "b jogs: control taken implicitly")
        r = await a.call("move", {"to": [0.1, 0, -0.5]})
        check(r["error"]["code"] == -32002 and r["error"]["data"]["holder"] == idb, f"a's move while b holds control: -32002 ({r['error']['message']})")
        r = await a.call("control", {"take": True})
        check(r["error"]["code"] == -32002, "a cannot take control from b")
        check((await a.result("stop")) == {}, "a's stop is accepted while b holds control")
        check((await b.result("control", {"take": False})) == {"control": False}, "b releases control")
        check("result" in await a.call("move", {"to": [0.1, 0, -0.5]}), "a's move now takes control")
        r = await b.call("jog", {})
        check(r["error"]["code"] == -32002, "b's jog refused now")
        await a.result("jog", {})
        a.ws.transport.abort()  # gone without a close frame: a crash, a pulled cable
        ev, _ = await wait_for_event(srv.url, lambda e: e.get("disconnect") == ida, 5)
        check({"control_lost": idb, "why": "released"} in ev, "b's release fired the callback (released)")
        check({"control_lost": ida, "why": "disconnected"} in ev, "a's disconnect released control and fired the callback (disconnected)")
        check({"jog_stopped": ida} in ev and ev.index({"jog_stopped": ida}) < ev.index({"disconnect": ida}),
              "a's jog dead-man (at_disconnect) ran, before the server's disconnect callback")
        check((await b.result("status"))["holder"] is None, "nobody holds control")
        check("result" in await b.call("move", {"to": [0, 0, -0.5]}), "b moves again")
        await b.close()


@case
async def static_files():
    tmp = tempfile.mkdtemp()
    www = os.path.join(tmp, "www")
    shutil.copytree(ARGS.www, www)
    with open(os.path.join(tmp, "secret.txt"), "w") as f:
        f.write("SECRET")
    os.symlink(os.path.join(tmp, "secret.txt"), os.path.join(www, "leak.txt"))
    with TestServer(ARGS.server, "--static", www) as srv:
        h, p = srv.host, srv.port
        index = open(os.path.join(ARGS.www, "index.html"), "rb").read()
        status, fields, body = http_get(h, p, "/")
        check(status == 200 and body == index and fields["content-type"] == "text/html; charset=utf-8", "GET / serves index.html as text/html")
        for target, ctype in [("/app.js", "text/javascript; charset=utf-8"), ("/style.css", "text/css; charset=utf-8"), ("/index.html?v=3", "text/html; charset=utf-8")]:
            status, fields, _ = http_get(h, p, target)
            check(status == 200 and fields["content-type"] == ctype and fields["x-content-type-options"] == "nosniff", f"GET {target}: {ctype}")
        status, fields, body = http_get(h, p, "/", method="HEAD")
        check(status == 200 and int(fields["content-length"]) == len(index) and body == b"", "HEAD /: the length, no body")
        for target in ["/missing.html", "/../secret.txt", "/%2e%2e/secret.txt", "/..%2fsecret.txt", "/%2e%2e%2fsecret.txt",
                       "/app.js/../../secret.txt", "/leak.txt", "//secret.txt", "/..\\secret.txt", "/%00", "/%zz",
                       "../secret.txt", "/.", "/" + "../" * 20 + "etc/passwd"]:
            status, _, body = http_get(h, p, target)
            check(status in (400, 404) and b"SECRET" not in body and b"root:" not in body, f"GET {target}: {status}")
        status, fields, _ = http_get(h, p, "/", method="POST")
        check(status == 405 and fields["allow"] == "GET, HEAD", "POST /: 405, Allow: GET, HEAD")
        s, status = raw_ws(h, p, path="/other")
        s.close()
        check(status == 404, "a WebSocket upgrade anywhere but /rpc: 404")
        s, status = raw_ws(h, p, headers=("Origin: http://evil.example",))
        s.close()
        check(status == 403, "a WebSocket from a page of another origin: 403")
        s, status = raw_ws(h, p, headers=(f"Origin: http://{h}:{p}",))
        s.close()
        check(status == 101, "from the server's own page: accepted")
        status, _, _ = http_get(h, p, "/", headers=("X-Big: " + "y" * 9000,))
        check(status == 431, f"a request with a 9 kB header is refused ({status})")
        status, _, body = http_get(h, p, "/")
        check(status == 200 and body == index, "and the server still serves")
    shutil.rmtree(tmp)


@case
async def shutdown():
    srv = TestServer(ARGS.server, "--publish-hz", 250)
    clients = [await Rpc.connect(srv.url) for _ in range(3)]
    await clients[0].result("subscribe", {"topics": ["motion"]})
    await asyncio.sleep(0.3)
    t0 = time.monotonic()
    srv.proc.send_signal(15)
    codes = []
    for c in clients:
        try:
            while True:
                await asyncio.wait_for(c.ws.recv(), 5)
        except websockets.ConnectionClosed as e:
            codes.append(e.code)
    rc = srv.stop()
    dt = time.monotonic() - t0
    check(codes == [1001] * 3, f"SIGTERM: every client closed with 1001 going away ({codes})")
    check(rc == 0 and dt < 3, f"the server exited 0 in {dt:.2f} s")


def main():
    global ARGS
    ap = argparse.ArgumentParser()
    ap.add_argument("--server", required=True)
    ap.add_argument("--www", required=True)
    ap.add_argument("--case", action="append", choices=sorted(CASES))
    ap.add_argument("--in-netns", action="store_true")
    ARGS = ap.parse_args()
    passed = failed = 0
    for name in ARGS.case or sorted(CASES):
        print(f"case {name}")
        t0 = time.monotonic()
        try:
            asyncio.run(CASES[name]())
            passed += 1
            print(f"case {name}: passed ({time.monotonic() - t0:.1f} s)")
        except Exception as e:  # noqa: BLE001 - report any failure of the case
            failed += 1
            print(f"case {name}: FAILED: {type(e).__name__}: {e}")
    if not ARGS.in_netns:
        print(f"{passed} passed, {failed} failed")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
