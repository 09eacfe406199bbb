#!/usr/bin/env python3
"""python-canopen's own CiA 402 homing (canopen.BaseNode402.homing()) homes
lindelta_simdrives on a real SocketCAN bus, one homing method after another:
the method (0x6098), speeds (0x6099:01/02), acceleration (0x609A) and home
offset (0x607C) written by SDO, then homing(); it must return True, the
statusword show bit 12 (homing attained), and the position (0x6064) read the
home offset there, give or take the drive's stop after the home event
(docs/homing.md). The index methods 33/34 search at a faster zero speed: the
index comes once per motor revolution, about 195 mm of slider, so a search
may have to travel that far. A drive scripted never to set bit 12
(tests/interop/homing_faults.yaml, homing_no_bit12) must make homing() time
out. Each check passes or fails with a message; the exit status is 1 if any
failed.

  canopen_homing_vs_simdrives.py --simdrives PATH --config YAML [--interface vcan0]

The hard-stop methods (-1/-2) are not covered: lindelta_simdrives without
--robot moves bare motors, which have no rail end to stop against.
"""
import argparse
import logging
import math
import os
import re
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from interop_common import Checks, drive_network, simdrives_running, wait_for  # noqa: E402
from simdrive_od import drive_od  # noqa: E402

NODES = (1, 2, 3)
HERE = os.path.dirname(os.path.abspath(__file__))
# config/lindelta.yaml's axes: 2^20 counts per motor revolution, 31 mm pulley radius.
COUNTS_PER_M = 1048576 / (2 * math.pi * 0.031)
HOME_SWITCH = 0.31        # [m] the home switches' edge in the test's config (sim.rails)
INDEX = 0.36              # [m] an index position (sim.rails): 50 mm above the edge, so no search starts on it
SEARCH_SPEED = 0.2        # [m/s] 0x6099:01
ZERO_SPEED = 0.002        # [m/s] 0x6099:02, the final approach to a switch's edge
# [m/s] 0x6099:02 for 33/34, which search the index at that speed alone: one
# revolution (2π · 31 mm ≈ 195 mm) at 2 mm/s would take 97 s; at 50 mm/s 3.9 s.
INDEX_ZERO_SPEED = 0.05
ACCEL = 20.0              # [m/s²] 0x609A
STEP = 0.02               # [s] the longest step lindelta_simdrives integrates (DriveRunner clamps to it)
HOMING_TIMEOUT = 60.0     # [s] for homing(); the longest search here takes 5 s, the qemu guest runs slow
NO_BIT12_TIMEOUT = 1.5    # [s] the negative case: the search is 60 mm at 2 mm/s, 30 s, so it times out first
BOOT_TIMEOUT = 10.0       # [s] from starting lindelta_simdrives to every drive's boot-up and first SDO answer
SDO_TRY = 0.5             # [s] one try of that first SDO; retried until BOOT_TIMEOUT

# (node, method): node 1 has polarity 1, so its home switch (on between the
# edge and the rail's top, the low-d end) is a negative one (21/22); node 2's
# polarity is -1 in the test's config, making it a positive one (19/20). The
# order keeps every search short: 22 ends at the home
# switch's edge), 34 moves up to the index 50 mm above it, 33 back onto it.
PLAN = [(1, 35), (1, 37), (1, 17), (1, 18), (1, 21), (1, 22), (1, 34), (1, 33), (2, 19), (2, 20)]


def counts(metres):
    return int(round(metres * COUNTS_PER_M))


def zero_speed(method):
    """[m/s] 0x6099:02 for a method."""
    return INDEX_ZERO_SPEED if method in (33, 34) else ZERO_SPEED


def tolerance(method):
    """[counts] how far past its home the drive may stand: it latches 0x607C at
    the event, then stops at 0x609A from the final approach's speed; it sees the
    event up to one integration step late and its stop takes effect up to one
    step later (two steps at 0x6099:02). 35/37 do not move."""
    if method in (35, 37):
        return 5
    v, a = counts(zero_speed(method)), counts(ACCEL)
    return int(2 * v * STEP + v * v / (2 * a)) + 10


def home_offset(method):
    """A 0x607C per method, each more than twice the largest tolerance (11,000
    counts for 33/34) from every other's, so that a homing that did not happen
    (the position still the last one's offset) is seen."""
    return 100000 * method + 123


def test_config(path):
    """config/lindelta.yaml with node 2's polarity reversed and the home switches
    and index at HOME_SWITCH (10 mm from where the bare motors start, d = 0.30 m),
    written to a temporary file; the URDF path made absolute."""
    with open(path) as f:
        lines = f.read().splitlines(keepends=True)
    out, node, done_sim = [], None, False
    for line in lines:
        m = re.match(r"\s*- node_id:\s*(\d+)", line)
        if m:
            node = int(m.group(1))
        if re.match(r"\s*urdf:\s*", line):
            name = line.split(":", 1)[1].split("#")[0].strip()
            line = line.replace(name, os.path.join(os.path.dirname(os.path.abspath(path)), name), 1)
        if node == 2 and re.match(r"\s*polarity:\s*1\b", line):
            line = re.sub(r"polarity:\s*1", "polarity: -1", line, count=1)
        out.append(line)
        if line.rstrip() == "sim:" and not done_sim:
            out.append(f"  rails: {{home_switch: {HOME_SWITCH}, index: {INDEX}}}\n")
            done_sim = True
    if not done_sim:
        out.append(f"sim:\n  rails: {{home_switch: {HOME_SWITCH}, index: {INDEX}}}\n")
    f = tempfile.NamedTemporaryFile("w", prefix="homing-", suffix=".yaml", delete=False)
    f.write("".join(out))
    f.close()
    return f.name


class Reasons(logging.Handler):
    """What python-canopen's homing() logged about why it ended."""

    def __init__(self):
        super().__init__(logging.INFO)
        self.messages = []

    def emit(self, record):
        self.messages.append(record.getMessage())


def setup_node(node):
    """TPDO1 statusword + position and TPDO2 mode display on every SYNC;
    RPDO1 controlword and RPDO2 mode sent at once (python-canopen transmits
    event-driven RPDOs itself); then BaseNode402's state machine on them."""
    node.pdo.read()
    t1, t2, r1, r2 = node.tpdo[1], node.tpdo[2], node.rpdo[1], node.rpdo[2]
    t1.clear(); t1.add_variable(0x6041); t1.add_variable(0x6064); t1.trans_type = 1; t1.enabled = True
    t2.clear(); t2.add_variable(0x6061); t2.trans_type = 1; t2.enabled = True
    r1.clear(); r1.add_variable(0x6040); r1.trans_type = 255; r1.enabled = True
    r2.clear(); r2.add_variable(0x6060); r2.trans_type = 255; r2.enabled = True
    node.pdo.save()
    node.setup_402_state_machine(read_pdos=False)


def configure(node, method, offset, zero=None):
    node.sdo[0x6098].raw = method
    node.sdo[0x6099][1].raw = counts(SEARCH_SPEED)
    node.sdo[0x6099][2].raw = counts(zero_speed(method) if zero is None else zero)
    node.sdo[0x609A].raw = counts(ACCEL)
    node.sdo[0x607C].raw = offset


def home_one(c, node, method, reasons):
    offset = home_offset(method)
    configure(node, method, offset)
    c.equal(f"node {node.id}, method {method}: 0x6098 reads back", node.sdo[0x6098].raw, method)
    c.equal(f"node {node.id}, method {method}: 0x607C reads back", node.sdo[0x607C].raw, offset)
    reasons.messages.clear()
    t0 = time.monotonic()
    ok = node.homing(timeout=HOMING_TIMEOUT)
    took = time.monotonic() - t0
    c.check(f"node {node.id}, method {method}: homing() returns True ({took:.1f} s)", ok is True,
            f"returned {ok!r}; python-canopen said {reasons.messages}")
    sw = node.sdo[0x6041].raw
    c.check(f"node {node.id}, method {method}: statusword bit 12 (homing attained) set, 13 clear",
            sw & 0x3000 == 0x1000, f"0x{sw:04X}")
    tol = tolerance(method)
    # The drive may still be settling its stop when homing() returns on bit 12.
    wait_for(lambda: abs(node.sdo[0x6064].raw - offset) <= tol, timeout=2.0, step=0.05)
    pos = node.sdo[0x6064].raw
    c.check(f"node {node.id}, method {method}: 0x6064 reads 0x607C = {offset} within {tol} counts",
            abs(pos - offset) <= tol, f"0x6064 = {pos} ({pos - offset:+d})")
    c.equal(f"node {node.id}, method {method}: mode display 6 (homing)", node.sdo[0x6061].raw, 6)
    # Power off: the next homing() enables again, so bit 4 rises from 0 (a real start edge).
    node.state = "SWITCH ON DISABLED"


def negative_case(c, node, reasons):
    offset = home_offset(34)
    configure(node, 34, offset, zero=ZERO_SPEED)  # slow: the search outlasts homing()'s timeout
    reasons.messages.clear()
    t0 = time.monotonic()
    ok = node.homing(timeout=NO_BIT12_TIMEOUT)
    took = time.monotonic() - t0
    c.check(f"node {node.id} (homing_no_bit12), method 34: homing() returns False", ok is False, f"returned {ok!r}")
    c.check(f"node {node.id} (homing_no_bit12): python-canopen gives up on its timeout",
            any("timeout" in m for m in reasons.messages), f"python-canopen said {reasons.messages}")
    c.check(f"node {node.id} (homing_no_bit12): no earlier than the {NO_BIT12_TIMEOUT} s timeout ({took:.1f} s)",
            took >= NO_BIT12_TIMEOUT, f"{took:.2f} s")
    sw = node.sdo[0x6041].raw
    c.check(f"node {node.id} (homing_no_bit12): statusword bit 12 clear", sw & 0x1000 == 0, f"0x{sw:04X}")
    node.state = "SWITCH ON DISABLED"
    time.sleep(0.2)
    sw = node.sdo[0x6041].raw
    c.check(f"node {node.id} (homing_no_bit12): still not homed after the search was stopped", sw & 0x1000 == 0,
            f"0x{sw:04X}")


class BootUps:
    """The boot-up frames (0x700 + node, one byte 0x00) heard since it was made:
    made before lindelta_simdrives starts, so none is missed."""

    def __init__(self, net):
        self.heard = {n: threading.Event() for n in NODES}
        for n in NODES:
            net.subscribe(0x700 + n, self._on)

    def _on(self, can_id, data, timestamp):
        if len(data) == 1 and data[0] == 0x00:
            self.heard[can_id - 0x700].set()


def first_answer(node, deadline):
    """0x1000 read until the drive answers or the deadline passes, each try
    SDO_TRY long: the drives' process may still be starting when the first
    request goes out, and a request nobody heard is never answered."""
    saved = node.sdo.RESPONSE_TIMEOUT
    node.sdo.RESPONSE_TIMEOUT = SDO_TRY
    try:
        while True:
            value = _device_type(node)
            if value or time.monotonic() > deadline:
                return value
    finally:
        node.sdo.RESPONSE_TIMEOUT = saved


def run(c, net, nodes, reasons, boots, t_start):
    with c.section("set-up: boot-up, PDOs, operational, SYNC from python-canopen"):
        deadline = t_start + BOOT_TIMEOUT
        for n in NODES:
            c.check(f"node {n}: boot-up (0x{0x700 + n:03X}, 0x00) within {BOOT_TIMEOUT:.0f} s",
                    boots.heard[n].wait(max(0.0, deadline - time.monotonic())), "none heard")
            value = first_answer(nodes[n], deadline)
            c.check(f"node {n}: answers SDO (0x1000 names CiA 402)", value & 0xFFFF == 402,
                    f"0x1000 = 0x{value:08X}" if value else f"no answer within {BOOT_TIMEOUT:.0f} s")
            setup_node(nodes[n])
        net.nmt.state = "OPERATIONAL"
        net.sync.start(0.01)
        for n in NODES:
            c.check(f"node {n}: TPDO1 statusword reaches BaseNode402", wait_for(lambda n=n: nodes[n].statusword != 0),
                    "statusword 0")
            c.check(f"node {n}: homing in 0x6502", nodes[n].is_op_mode_supported("HOMING"),
                    f"0x{nodes[n].sdo[0x6502].raw:08X}")
    for n, method in PLAN:
        with c.section(f"node {n}: method {method}"):
            home_one(c, nodes[n], method, reasons)
    with c.section("node 3: homing_no_bit12"):
        negative_case(c, nodes[3], reasons)
    net.sync.stop()


def _device_type(node):
    try:
        return node.sdo[0x1000].raw
    except Exception:  # noqa: BLE001 - not up yet
        return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--simdrives", required=True)
    ap.add_argument("--config", required=True)
    ap.add_argument("--interface", default="vcan0")
    args = ap.parse_args()
    c = Checks("python-canopen homing() vs lindelta_simdrives")
    reasons = Reasons()
    logging.getLogger("canopen.profiles.p402").addHandler(reasons)
    logging.getLogger("canopen.profiles.p402").setLevel(logging.INFO)

    config = test_config(args.config)
    net, nodes = drive_network(args.interface, NODES, drive_od)
    boots = BootUps(net)
    command = [args.simdrives, "--config", config, "--interface", args.interface,
               "--faults", os.path.join(HERE, "homing_faults.yaml")]
    try:
        with simdrives_running(c, command, net) as t_start:
            run(c, net, nodes, reasons, boots, t_start)
    finally:
        net.disconnect()
        if any(not ok for _, ok, _ in c.results):
            with open(config) as f:
                print("its config (" + config + "):\n" + f.read())
        os.unlink(config)
    failed = sum(1 for _, ok, _ in c.results if not ok)
    if not failed and c.results:
        print(f"{len(c.results)} checks passed", flush=True)
    return c.summary()


if __name__ == "__main__":
    sys.exit(main())
