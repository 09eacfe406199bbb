"""What the serve tests and the loopback benchmark share: the test server as
a child process, a JSON-RPC client on Python `websockets`, and a raw socket
client for what a well-behaved library will not do (never read, go silent,
send broken frames)."""
import asyncio
import base64
import json
import os
import select
import signal
import socket
import struct
import subprocess
import tempfile
import time

import websockets


class TestServer:
    """serve_test_server with `args`; .port once it listens."""

    def __init__(self, binary, *args, listen="127.0.0.1:0"):
        self.host = listen.rsplit(":", 1)[0]
        # The server's log goes to a file: a pipe nobody drains would block its threads when full.
        self.log_file = tempfile.TemporaryFile(mode="w+")
        self.proc = subprocess.Popen([binary, "--listen", listen, *map(str, args)], stdout=subprocess.PIPE,
                                     stderr=self.log_file, text=True)
        ready, _, _ = select.select([self.proc.stdout], [], [], 10)
        line = self.proc.stdout.readline() if ready else ""
        if not line.startswith("listening "):
            self.proc.kill()
            raise RuntimeError(f"serve_test_server did not start: {line!r} {self.read_log()!r}")
        self.port = int(line.split()[1])
        self.url = f"ws://{self.host}:{self.port}/rpc"

    def stop(self, timeout=10):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
        try:
            rc = self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            raise AssertionError("serve_test_server did not stop within %s s of SIGTERM" % timeout)
        self.log = self.read_log()
        return rc

    def read_log(self):
        self.log_file.seek(0)
        return self.log_file.read()

    def __enter__(self):
        return self

    def __exit__(self, kind, value, tb):
        if self.proc.poll() is None:
            self.stop()
        if kind is not None:  # the case failed: what the server said, for the diagnosis
            lines = self.read_log().splitlines()
            print("server log (last 40 lines):\n  " + "\n  ".join(lines[-40:]))


class Rpc:
    """A JSON-RPC client: call() waits for its reply; notifications are kept."""

    def __init__(self, ws):
        self.ws = ws
        self.next_id = 1
        self.notes = []

    @classmethod
    async def connect(cls, url, **kw):
        kw.setdefault("max_size", 1 << 22)
        return cls(await websockets.connect(url, **kw))

    async def call(self, method, params=None, timeout=10):
        msg = {"jsonrpc": "2.0", "id": self.next_id, "method": method}
        self.next_id += 1
        if params is not None:
            msg["params"] = params
        await self.ws.send(json.dumps(msg))
        return await self.reply(msg["id"], timeout)

    async def reply(self, id, timeout=10):
        deadline = time.monotonic() + timeout
        while True:
            m = json.loads(await asyncio.wait_for(self.ws.recv(), max(0.01, deadline - time.monotonic())))
            if "id" in m and m["id"] == id:
                return m
            if "id" not in m:
                m["_at"] = time.monotonic()  # when it arrived here
                self.notes.append(m)

    async def result(self, method, params=None):
        r = await self.call(method, params)
        if "result" not in r:
            raise AssertionError(f"{method} {params}: {r}")
        return r["result"]

    async def close(self):
        await self.ws.close()


def frame(payload, opcode=1, mask=True, fin=True, rsv=0):
    """One WebSocket frame as a client sends it (masked unless told not to)."""
    if isinstance(payload, str):
        payload = payload.encode()
    head = bytes([(0x80 if fin else 0) | (rsv << 4) | opcode])
    n = len(payload)
    m = 0x80 if mask else 0
    if n < 126:
        head += bytes([m | n])
    elif n < 65536:
        head += bytes([m | 126]) + struct.pack("!H", n)
    else:
        head += bytes([m | 127]) + struct.pack("!Q", n)
    if not mask:
        return head + payload
    key = os.urandom(4)
    return head + key + bytes(b ^ key[i % 4] for i, b in enumerate(payload))


def raw_ws(host, port, path="/rpc", headers=(), rcvbuf=None):
    """A WebSocket handshake on a plain socket: (socket, HTTP status)."""
    s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    if rcvbuf:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, rcvbuf)
    s.settimeout(10)
    s.connect((host, port))
    key = base64.b64encode(os.urandom(16)).decode()
    lines = [f"GET {path} HTTP/1.1", f"Host: {host}:{port}", "Upgrade: websocket", "Connection: Upgrade",
             f"Sec-WebSocket-Key: {key}", "Sec-WebSocket-Version: 13", *headers]
    s.sendall(("\r\n".join(lines) + "\r\n\r\n").encode())
    resp = b""
    while b"\r\n\r\n" not in resp:
        chunk = s.recv(1)
        if not chunk:
            break
        resp += chunk
    status = int(resp.split()[1]) if resp else 0
    return s, status


def http_get(host, port, target, method="GET", headers=()):
    """A raw HTTP/1.1 request (the target sent exactly as given): (status, headers, body)."""
    with socket.create_connection((host, port), timeout=10) as s:
        lines = [f"{method} {target} HTTP/1.1", f"Host: {host}:{port}", "Connection: close", *headers]
        s.sendall(("\r\n".join(lines) + "\r\n\r\n").encode())
        data = b""
        while True:
            chunk = s.recv(65536)
            if not chunk:
                break
            data += chunk
    head, _, body = data.partition(b"\r\n\r\n")
    if not head:
        return 0, {}, b""
    first, *rest = head.decode("latin-1").split("\r\n")
    fields = {k.strip().lower(): v.strip() for k, v in (line.split(":", 1) for line in rest if ":" in line)}
    return int(first.split()[1]), fields, body


def percentiles(xs):
    xs = sorted(xs)
    pick = lambda q: xs[min(len(xs) - 1, int(q * len(xs)))]
    return pick(0.5), pick(0.99), xs[-1]


def cpu_seconds(pid):
    """utime + stime of a process, in seconds (/proc/PID/stat)."""
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
