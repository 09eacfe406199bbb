"""What the interop checks share: a python-can SocketCAN bus for
python-canopen, a list of named checks that keeps going after a failure, and
waiting on a condition with a lenient timeout (inside the qemu guest time is
meaningless: these check protocol behaviour only)."""
import socket
import sys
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
