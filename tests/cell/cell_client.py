"""What the cell's tests and its loopback measurements share: the cell test
server (lindelta_ctrl serve with the cycle's allocations counted) as a child
process on a temporary config and output folder, and a JSON-RPC client on
Python `websockets` whose reader task sorts replies from notifications, so
calls can be in flight while 1 kHz of `motion` arrives."""
import asyncio
import json
import os
import select
import shutil
import signal
import subprocess
import tempfile
import time

import websockets


class CellServer:
    """cell_test_server (or lindelta_ctrl serve) on a copy of config/ with `extra` YAML appended
    (and `edit`, if given, applied to the copy's text first)."""

    def __init__(self, binary, source, *args, extra="", listen="127.0.0.1:0", edit=None):
        self.dir = tempfile.mkdtemp(prefix="cell-test-")
        for f in ("lindelta.yaml", "lindelta.urdf"):
            shutil.copy(os.path.join(source, "config", f), self.dir)
        self.config = os.path.join(self.dir, "lindelta.yaml")
        if edit:
            with open(self.config) as f:
                text = edit(f.read())
            with open(self.config, "w") as f:
                f.write(text)
        with open(self.config, "a") as f:
            f.write("\n" + extra)
        self.out = os.path.join(self.dir, "out")
        self.log_file = tempfile.TemporaryFile(mode="w+")
        sub = ["serve"] if os.path.basename(binary) == "lindelta_ctrl" else []  # the program itself, or the test server
        at = ["--listen", listen] if listen else []  # None: the program's default address
        self.proc = subprocess.Popen([binary, *sub, "--config", self.config, "--out", self.out, *at, *args],
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=self.log_file, text=True)
        line = self.readline(20)
        if not line.startswith("listening "):
            self.proc.kill()
            raise RuntimeError(f"cell_test_server did not start: {line!r} {self.read_log()[-2000:]!r}")
        self.port = int(line.split()[1])
        self.host = (listen or "127.0.0.1:7470").rsplit(":", 1)[0]
        self.url = f"ws://{self.host}:{self.port}/rpc"

    def readline(self, timeout):
        ready, _, _ = select.select([self.proc.stdout], [], [], timeout)
        return self.proc.stdout.readline() if ready else ""

    def mark(self):
        self.proc.stdin.write("mark\n")
        self.proc.stdin.flush()
        line = self.readline(5)
        assert line.startswith("marked "), line
        return int(line.split()[1])

    def wait(self, timeout=20):
        try:
            rc = self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            raise AssertionError(f"the server did not exit within {timeout} s")
        self.rest = self.proc.stdout.read()
        return rc

    def signal(self, sig=signal.SIGTERM):
        self.proc.send_signal(sig)

    def read_log(self):
        self.log_file.seek(0)
        return self.log_file.read()

    def rss_kb(self):
        with open(f"/proc/{self.proc.pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
        return 0

    def __enter__(self):
        return self

    def __exit__(self, kind, value, tb):
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()
        if kind is not None:
            n = int(os.environ.get("CELL_LOG_LINES", "40"))
            print(f"server log (last {n} lines):\n  " + "\n  ".join(self.read_log().splitlines()[-n:]))
        shutil.rmtree(self.dir, ignore_errors=True)


class Client:
    """JSON-RPC over one WebSocket; notifications by topic in .notes[topic]."""

    def __init__(self, ws):
        self.ws = ws
        self.next_id = 1
        self.pending = {}
        self.notes = {}
        self.sent_at = {}
        self.reader = asyncio.get_event_loop().create_task(self._read())

    @classmethod
    async def connect(cls, url, **kw):
        kw.setdefault("max_size", 1 << 22)
        return cls(await websockets.connect(url, **kw))

    async def _read(self):
        try:
            async for text in self.ws:
                m = json.loads(text)
                now = time.monotonic()
                if "id" in m and m["id"] in self.pending:
                    m["_at"] = now
                    self.pending.pop(m["id"]).set_result(m)
                elif "method" in m:
                    m["params"]["_at"] = now
                    self.notes.setdefault(m["method"], []).append(m["params"])
        except websockets.ConnectionClosed:
            pass
        for f in self.pending.values():
            if not f.done():
                f.set_exception(ConnectionError("closed"))

    def send(self, method, params=None):
        """Sends a call; returns the future of its reply (with _sent, _at)."""
        i = self.next_id
        self.next_id += 1
        msg = {"jsonrpc": "2.0", "id": i, "method": method}
        if params is not None:
            msg["params"] = params
        fut = asyncio.get_event_loop().create_future()
        self.pending[i] = fut
        self.sent_at[i] = time.monotonic()
        asyncio.get_event_loop().create_task(self.ws.send(json.dumps(msg)))
        return fut

    async def call(self, method, params=None, timeout=30):
        fut = self.send(method, params)
        sent = time.monotonic()
        m = await asyncio.wait_for(fut, timeout)
        m["_sent"] = sent
        return m

    async def result(self, method, params=None, timeout=30):
        r = await self.call(method, params, timeout)
        if "result" not in r:
            raise AssertionError(f"{method} {params}: {r}")
        return r["result"]

    async def error(self, method, params=None, timeout=30):
        r = await self.call(method, params, timeout)
        if "error" not in r:
            raise AssertionError(f"{method} {params}: expected an error, got {r}")
        return r["error"]

    async def raw(self, text, timeout=10):
        """Sends text as it is; the next reply (anything with an id)."""
        fut = asyncio.get_event_loop().create_future()
        self.pending[None] = fut
        await self.ws.send(text)
        return await asyncio.wait_for(fut, timeout)

    async def wait_note(self, topic, pred=lambda p: True, timeout=30, since=0):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            for p in self.notes.get(topic, [])[since:]:
                if pred(p):
                    return p
            await asyncio.sleep(0.005)
        raise AssertionError(f"no {topic} notification as expected within {timeout} s: last {self.notes.get(topic, [])[-3:]}")

    async def close(self):
        await self.ws.close()

    def abort(self):
        """Drops the TCP connection without a close frame (a crashed client)."""
        self.ws.transport.abort()


def percentiles(xs):
    xs = sorted(xs)
    pick = lambda q: xs[min(len(xs) - 1, int(q * len(xs)))]
    return pick(0.5), pick(0.99), xs[-1]
