"""What the interop checks share: a python-can SocketCAN bus for
python-canopen, a list of named checks that keeps going after a failure, and
waiting on a condition with a lenient timeout (inside the qemu guest time is
meaningless: these check protocol behaviour only)."""
import contextlib
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
import traceback

import can
from can.interfaces.socketcan import SocketcanBus

TIMEOUT = 10.0  # [s] for anything that should happen "soon"


def bcm_available():
    """Whether this kernel has the SocketCAN broadcast manager (can-bcm)."""
    try:
        s = socket.socket(socket.PF_CAN, socket.SOCK_DGRAM, socket.CAN_BCM)
    except OSError:
        return False
    s.close()
    return True


class Bus(SocketcanBus):
    """python-can's SocketCAN bus. Periodic frames (python-canopen's SYNC
    producer, heartbeats) go through the kernel's broadcast manager when this
    kernel has one; the vcan guest's kernel loads no can-bcm module, and there
    python-can's own thread-based cyclic task sends them instead."""

    HAS_BCM = bcm_available()

    def _send_periodic_internal(self, msgs, period, duration=None, autostart=True, modifier_callback=None):
        if self.HAS_BCM:
            return super()._send_periodic_internal(msgs, period, duration, autostart, modifier_callback)
        return can.BusABC._send_periodic_internal(self, msgs, period, duration, autostart, modifier_callback)


def wait_for(condition, timeout=TIMEOUT, step=0.005):
    """Polls condition() until it is true (returns True) or timeout passes (False)."""
    end = time.monotonic() + timeout
    while True:
        if condition():
            return True
        if time.monotonic() > end:
            return False
        time.sleep(step)


def drive_network(interface, node_ids, od):
    """python-canopen on `interface` with a CiA 402 node per id (object
    dictionary from od()), every timeout of python-canopen's set to TIMEOUT.
    Returns the connected network and the nodes by id."""
    import canopen
    from canopen.profiles.p402 import BaseNode402

    net = canopen.Network(Bus(channel=interface))
    net.connect()
    nodes = {}
    for n in node_ids:
        node = BaseNode402(n, od())
        net.add_node(node)
        node.sdo.RESPONSE_TIMEOUT = TIMEOUT
        for attr in ("TIMEOUT_RESET_FAULT", "TIMEOUT_SWITCH_OP_MODE", "TIMEOUT_SWITCH_STATE_FINAL",
                     "TIMEOUT_SWITCH_STATE_SINGLE", "TIMEOUT_CHECK_TPDO"):
            setattr(node, attr, TIMEOUT)
        nodes[n] = node
    return net, nodes


@contextlib.contextmanager
def simdrives_running(checks, command, net):
    """lindelta_simdrives (`command`) running, its output kept in a file;
    yields the time it was started. Afterwards: the network's SYNC stopped,
    SIGTERM, the exit status 0 checked, and its output printed if any check
    failed."""
    log = tempfile.NamedTemporaryFile(prefix="simdrives-", suffix=".out", delete=False)
    t_start = time.monotonic()
    proc = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT)
    try:
        yield t_start
    finally:
        try:
            net.sync.stop()
        except Exception:  # noqa: BLE001 - already stopped
            pass
        proc.send_signal(signal.SIGTERM)
        try:
            rc = proc.wait(timeout=TIMEOUT)
        except subprocess.TimeoutExpired:
            proc.kill()
            rc = "killed"
        checks.equal("lindelta_simdrives exits 0 on SIGTERM", rc, 0)
        log.close()
        with open(log.name, errors="replace") as f:
            out = f.read()
        os.unlink(log.name)
        if any(not ok for _, ok, _ in checks.results):
            print("lindelta_simdrives output:\n" + out)


class Checks:
    """Named checks: each passes or fails with a message; a failure does not
    stop the others. summary() prints the count and returns the exit status."""

    def __init__(self, title):
        self.title = title
        self.results = []

    def check(self, name, ok, detail=""):
        ok = bool(ok)
        self.results.append((name, ok, detail))
        print(f"{'PASS' if ok else 'FAIL'}  {name}" + ("" if ok else f": {detail}"), flush=True)
        return ok

    def equal(self, name, got, want):
        return self.check(name, got == want, f"got {got!r}, want {want!r}")

    def section(self, name):
        return _Section(self, name)

    def summary(self):
        failed = [n for n, ok, _ in self.results if not ok]
        print(f"{self.title}: {len(self.results)} checks, {len(failed)} failed", flush=True)
        for n in failed:
            print(f"  failed: {n}", flush=True)
        return 1 if failed or not self.results else 0


class _Section:
    """An exception inside a section is one failed check naming the section."""

    def __init__(self, checks, name):
        self.checks, self.name = checks, name

    def __enter__(self):
        print(f"--- {self.name}", flush=True)
        return self

    def __exit__(self, kind, value, tb):
        if kind is None:
            return False
        if kind is KeyboardInterrupt:
            return False
        self.checks.check(f"{self.name}: runs to the end", False,
                          f"{kind.__name__}: {value}\n" + "".join(traceback.format_tb(tb)))
        return True  # go on with the next section


def abort_code(action):
    """Runs action(); the SDO abort code it raised, or a description of what else happened."""
    from canopen.sdo.exceptions import SdoAbortedError
    try:
        action()
    except SdoAbortedError as e:
        return e.code
    except Exception as e:  # noqa: BLE001 - reported as the check's result
        return f"{type(e).__name__}: {e}"
    return "no abort"


def hexcode(code):
    return f"0x{code:08X}" if isinstance(code, int) else str(code)


def die(msg):
    print(f"ERROR: {msg}", file=sys.stderr, flush=True)
    sys.exit(1)
