#!/usr/bin/env python3
"""python-canopen (an independent CANopen stack) as the master of
lindelta_simdrives on a real SocketCAN bus: boot-up, NMT, SDO (expedited,
segmented, aborts), PDO mapping read and remapped with python-canopen's PDO
API, SYNC-driven TPDOs, the CiA 402 state machine by canopen.profiles.p402,
EMCY (also from a fault script, tests/interop/faults.yaml) and the heartbeat
consumer. Each check passes or fails with a message;
the exit status is 1 if any failed.

  canopen_master_vs_simdrives.py --simdrives PATH --config YAML [--interface vcan0]
"""
import argparse
import os
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import can  # noqa: E402
from canopen.sdo.exceptions import SdoCommunicationError  # noqa: E402

from interop_common import TIMEOUT, Bus, Checks, abort_code, drive_network, hexcode, simdrives_running, wait_for  # noqa: E402
from simdrive_od import drive_od  # noqa: E402

NODES = (1, 2, 3)          # config/lindelta.yaml's axes
MASTER_ID = 0x7F           # the heartbeat this master produces for the drive's consumer
DEVICE_NAME = b"lindelta simulated CiA 402 drive"
PRE_OP, OPERATIONAL, STOPPED, BOOT_UP = 0x7F, 0x05, 0x04, 0x00
# CiA 301 abort codes
NO_OBJECT, NO_SUB, READ_ONLY = 0x06020000, 0x06090011, 0x06010002
BAD_COMMAND = 0x05040001
TOO_LONG, TOO_SHORT, BAD_VALUE, TOO_HIGH, NOT_MAPPABLE = 0x06070012, 0x06070013, 0x06090030, 0x06090031, 0x06040041
# EMCY codes (CiA 301 / 402)
EMCY_PDO_LENGTH, EMCY_HEARTBEAT = 0x8210, 0x8130


class Frames:
    """Every frame of some COB-IDs as received (time, data), for checks on the
    wire: through python-canopen's network, or on a socket of its own (which
    also sees what python-canopen sends, e.g. its SYNC)."""

    def __init__(self, network, ids, interface=None):
        self.lock = threading.Lock()
        self.seen = {i: [] for i in ids}
        self.notifier = None
        if interface:
            self.bus = Bus(channel=interface)
            self.notifier = can.Notifier(self.bus, [lambda m: self._on(m.arbitration_id, m.data, m.timestamp)])
        else:
            for i in ids:
                network.subscribe(i, self._on)

    def _on(self, can_id, data, timestamp):
        if can_id not in self.seen:
            return
        with self.lock:
            self.seen[can_id].append((time.monotonic(), bytes(data)))

    def close(self):
        if self.notifier:
            self.notifier.stop()
            self.bus.shutdown()

    def since(self, can_id, t0):
        with self.lock:
            return [d for t, d in self.seen[can_id] if t >= t0]

    def wait(self, can_id, t0, match=lambda d: True, timeout=TIMEOUT):
        """The first frame of can_id after t0 that matches, or None."""
        found = []

        def any_match():
            found[:] = [d for d in self.since(can_id, t0) if match(d)]
            return bool(found)
        return found[0] if wait_for(any_match, timeout) else None


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--simdrives", required=True)
    ap.add_argument("--config", required=True)
    ap.add_argument("--interface", default="vcan0")
    args = ap.parse_args()
    c = Checks("python-canopen master vs lindelta_simdrives")

    net, nodes = drive_network(args.interface, NODES, drive_od)
    hb = Frames(net, [0x700 + n for n in NODES])
    sdo_tx = Frames(net, [0x581])
    pdos = Frames(net, [0x181, 0x281, 0x381, 0x80], args.interface)
    d = nodes[1]
    command = [args.simdrives, "--config", args.config, "--interface", args.interface,
               "--faults", os.path.join(os.path.dirname(os.path.abspath(__file__)), "faults.yaml")]
    try:
        with simdrives_running(c, command, net) as t_start:
            run(c, net, nodes, d, hb, sdo_tx, pdos, t_start)
    finally:
        pdos.close()
        net.disconnect()
    return c.summary()


def emcy_in_log(node, code):
    """The first EMCY with this code in the node's EMCY log (waiting for it), or None."""
    found = []

    def seen():
        found[:] = [e for e in node.emcy.log if e.code == code]
        return bool(found)
    return found[0] if wait_for(seen) else None


def heartbeat_state(hb, n, t0, state):
    return hb.wait(0x700 + n, t0, lambda b: len(b) == 1 and b[0] == state)


def run(c, net, nodes, d, hb, sdo_tx, pdos, t_start):
    with c.section("boot-up"):
        for n in NODES:
            c.check(f"node {n}: boot-up message (0x{0x700 + n:03X}, one byte 0x00)",
                    heartbeat_state(hb, n, t_start, BOOT_UP) is not None, "none heard")

    with c.section("SDO expedited"):
        for n in NODES:
            dt = nodes[n].sdo[0x1000].raw
            c.check(f"node {n}: 0x1000 device type names CiA 402", dt & 0xFFFF == 402, f"0x{dt:08X}")
            c.equal(f"node {n}: 0x1018:4 serial number is the node id", nodes[n].sdo[0x1018][4].raw, n)
        t0 = time.monotonic()
        d.sdo[0x1017].raw = 50
        c.equal("0x1017 written 50 ms reads back", d.sdo[0x1017].raw, 50)
        r = sdo_tx.wait(0x581, t0, lambda b: b[0] == 0x60)
        c.check("expedited download answered by 0x60 (initiate download response)", r is not None, "no 0x60")
        c.check("heartbeat every 50 ms: pre-operational (0x7F) after boot-up",
                heartbeat_state(hb, 1, time.monotonic(), PRE_OP) is not None, "no 0x7F heartbeat")
        d.sdo[0x6060].raw = 8
        c.check("0x6060 = 8 (CSP): 0x6061 shows 8", wait_for(lambda: d.sdo[0x6061].raw == 8), f"0x6061 = {d.sdo[0x6061].raw}")
        d.sdo[0x60C2][1].raw = 10
        c.equal("0x60C2:1 written 10 reads back", d.sdo[0x60C2][1].raw, 10)
        d.sdo[0x60C2][2].raw = -3
        c.equal("0x60C2:2 written -3 (signed) reads back", d.sdo[0x60C2][2].raw, -3)
        d.sdo[0x607A].raw = -123456
        c.equal("0x607A written -123456 (INTEGER32) reads back", d.sdo[0x607A].raw, -123456)
        c.check("0x6502 names CSP and CST", d.is_op_mode_supported("CYCLIC SYNCHRONOUS POSITION") and
                d.is_op_mode_supported("CYCLIC SYNCHRONOUS TORQUE"), f"0x{d.sdo[0x6502].raw:08X}")

    with c.section("SDO segmented"):
        t0 = time.monotonic()
        name = d.sdo.upload(0x1008, 0)
        c.equal("0x1008 device name (segmented upload)", name, DEVICE_NAME)
        first = sdo_tx.since(0x581, t0)
        c.check("0x1008 came segmented: initiate response 0x41 with size 32",
                first and first[0][0] == 0x41 and int.from_bytes(first[0][4:8], "little") == len(DEVICE_NAME),
                f"first answer {first[0].hex() if first else None}")
        c.equal("0x1008 took 1 + 5 segments", len(sdo_tx.since(0x581, t0)), 1 + 5)
        data = bytes(range(0x41, 0x41 + 23))
        d.sdo.download(0x2000, 0, data)  # 23 bytes: segmented
        c.equal("0x2000 user data: 23 bytes downloaded segmented read back", d.sdo.upload(0x2000, 0), data)
        d.sdo.download(0x2000, 0, b"\x01\x02\x03", force_segment=True)
        c.equal("0x2000: 3 bytes downloaded segmented read back (expedited upload)", d.sdo.upload(0x2000, 0), b"\x01\x02\x03")
        d.sdo.download(0x2000, 0, b"\x0a\x0b")
        c.equal("0x2000: 2 bytes downloaded expedited read back", d.sdo.upload(0x2000, 0), b"\x0a\x0b")
        with d.sdo[0x1008].open("rb") as f:  # python-canopen's streaming reader
            c.equal("0x1008 read as a file object", f.read(), DEVICE_NAME)

        def block_upload():
            with d.sdo[0x1008].open("rb", block_transfer=True) as f:
                f.read()
        got = abort_code(block_upload)
        c.check("block upload (no block transfer here): abort 0x05040001 (command specifier)", got == BAD_COMMAND,
                f"got {hexcode(got)}")
        c.equal("after the refused block upload: 0x1008 by segmented upload", d.sdo.upload(0x1008, 0), DEVICE_NAME)

    with c.section("SDO aborts"):
        s = d.sdo
        for what, action, want in [
            ("upload of a missing object 0x1234", lambda: s.upload(0x1234, 0), NO_OBJECT),
            ("download to a missing object 0x1234", lambda: s.download(0x1234, 0, b"\0\0"), NO_OBJECT),
            ("upload of a missing sub-index 0x1018:07", lambda: s.upload(0x1018, 7), NO_SUB),
            ("download to a missing sub-index 0x60C2:05", lambda: s.download(0x60C2, 5, b"\1"), NO_SUB),
            ("download to read-only 0x6041 statusword", lambda: s.download(0x6041, 0, b"\0\0"), READ_ONLY),
            ("download to const 0x1000 device type", lambda: s.download(0x1000, 0, b"\0\0\0\0"), READ_ONLY),
            ("segmented download to const 0x1008 device name", lambda: s.download(0x1008, 0, b"new name!"), READ_ONLY),
            ("4 bytes to UNSIGNED16 0x1017", lambda: s.download(0x1017, 0, b"\x32\0\0\0"), TOO_LONG),
            ("1 byte to UNSIGNED16 0x1017", lambda: s.download(0x1017, 0, b"\x32"), TOO_SHORT),
            ("0x6060 = 9 (CSV, not in 0x6502)", lambda: s.download(0x6060, 0, b"\x09"), BAD_VALUE),
            ("0x605A quick stop option 9", lambda: s.download(0x605A, 0, b"\x09\0"), TOO_HIGH),
            ("0x1003 error history set to 3 (only 0 clears)", lambda: s.download(0x1003, 0, b"\x03"), BAD_VALUE),
        ]:
            got = abort_code(action)
            c.check(f"{what}: abort {hexcode(want)}", got == want, f"got {hexcode(got)}")
        c.equal("after the aborts: SDO still answers (0x1017)", s[0x1017].raw, 50)

    with c.section("NMT"):
        t0 = time.monotonic()
        d.nmt.state = "OPERATIONAL"
        c.check("NMT start: heartbeat says operational (0x05)", heartbeat_state(hb, 1, t0, OPERATIONAL), "none")
        t0 = time.monotonic()
        d.nmt.state = "STOPPED"
        c.check("NMT stop: heartbeat says stopped (0x04)", heartbeat_state(hb, 1, t0, STOPPED), "none")
        d.sdo.RESPONSE_TIMEOUT = 1.0
        got = abort_code(lambda: d.sdo.upload(0x1017, 0))
        d.sdo.RESPONSE_TIMEOUT = TIMEOUT
        c.check("stopped: no SDO answer (python-canopen times out)", isinstance(got, str) and "SdoCommunicationError" in got,
                f"got {hexcode(got)}")
        t0 = time.monotonic()
        d.nmt.state = "PRE-OPERATIONAL"
        c.check("NMT enter pre-operational: heartbeat 0x7F", heartbeat_state(hb, 1, t0, PRE_OP), "none")
        d.sdo.download(0x2000, 0, b"kept")
        t0 = time.monotonic()
        d.nmt.state = "RESET COMMUNICATION"
        c.check("NMT reset communication: a new boot-up", heartbeat_state(hb, 1, t0, BOOT_UP), "none")
        c.equal("reset communication: 0x1017 back to its default 0", d.sdo[0x1017].raw, 0)
        c.equal("reset communication: application object 0x2000 kept", d.sdo.upload(0x2000, 0), b"kept")
        c.equal("reset communication: 0x6060 kept (8)", d.sdo[0x6060].raw, 8)
        t0 = time.monotonic()
        d.nmt.state = "RESET"
        c.check("NMT reset node: a new boot-up", heartbeat_state(hb, 1, t0, BOOT_UP), "none")
        c.equal("reset node: 0x2000 back to empty", d.sdo.upload(0x2000, 0), b"")
        c.equal("reset node: 0x6060 back to 0", d.sdo[0x6060].raw, 0)
        for n in NODES:
            nodes[n].sdo[0x1017].raw = 50
        for state, code in (("OPERATIONAL", OPERATIONAL), ("PRE-OPERATIONAL", PRE_OP)):
            t0 = time.monotonic()
            net.nmt.state = state  # broadcast (node id 0)
            for n in NODES:
                c.check(f"node {n}: heartbeat 0x{code:02X} after a broadcast NMT {state}",
                        heartbeat_state(hb, n, t0, code), "none")
        d.sdo[0x6060].raw = 8
        d.sdo[0x60C2][1].raw = 10

    with c.section("PDO mapping read"):
        d.pdo.read()
        want_t = {1: [(0x6041, 0)], 2: [(0x6041, 0), (0x6061, 0)], 3: [], 4: []}
        want_r = {1: [(0x6040, 0)], 2: [(0x6040, 0), (0x6060, 0)], 3: [], 4: []}
        for k in range(1, 5):
            c.equal(f"TPDO{k} default mapping", [(v.index, v.subindex) for v in d.tpdo[k]], want_t[k])
            c.equal(f"RPDO{k} default mapping", [(v.index, v.subindex) for v in d.rpdo[k]], want_r[k])
            c.equal(f"TPDO{k} enabled (COB-ID bit 31 clear) only for 1 and 2", d.tpdo[k].enabled, k <= 2)
            c.equal(f"TPDO{k} COB-ID 0x{0x80 + 0x100 * k + 1:03X}", d.tpdo[k].cob_id, 0x80 + 0x100 * k + 1)
            c.equal(f"TPDO{k} says no RTR (COB-ID bit 30; the drive answers no remote frames)", d.tpdo[k].rtr_allowed, False)

    with c.section("PDO remap and save"):
        t1, t2, t3, r1, r2 = d.tpdo[1], d.tpdo[2], d.tpdo[3], d.rpdo[1], d.rpdo[2]
        t1.clear(); t1.add_variable(0x6041); t1.add_variable(0x6064); t1.trans_type = 1
        t2.clear(); t2.add_variable(0x6077); t2.add_variable(0x6061); t2.trans_type = 2
        t3.clear(); t3.add_variable(0x606C); t3.trans_type = 255; t3.event_timer = 20; t3.enabled = True
        r1.clear(); r1.add_variable(0x6040); r1.add_variable(0x607A); r1.trans_type = 255
        r2.clear(); r2.add_variable(0x6060); r2.trans_type = 255
        d.pdo.save()
        mine = {(kind, k): [(v.index, v.subindex, v.length) for v in m]
                for kind, maps in (("T", d.tpdo), ("R", d.rpdo)) for k, m in maps.items()}
        d.pdo.read()
        back = {(kind, k): [(v.index, v.subindex, v.length) for v in m]
                for kind, maps in (("T", d.tpdo), ("R", d.rpdo)) for k, m in maps.items()}
        c.equal("saved mappings read back the same (4 TPDOs, 4 RPDOs)", back, mine)
        c.equal("TPDO3 enabled by the save, event timer 20 ms", (t3.enabled, t3.trans_type, t3.event_timer), (True, 255, 20))
        c.equal("TPDO2 transmission type 2", d.tpdo[2].trans_type, 2)
        t4 = d.tpdo[4]
        t4.clear(); t4.add_variable(0x1017); t4.enabled = False
        got = abort_code(t4.save)
        c.check("mapping 0x1017 (not mappable) into TPDO4: abort 0x06040041", got == NOT_MAPPABLE, f"got {hexcode(got)}")
        t4.clear()
        s = d.sdo
        got = abort_code(lambda: s.download(0x1A00, 1, (0x60770010).to_bytes(4, "little")))
        c.check("changing a mapping entry of a valid TPDO: refused (CiA 301: invalidate first)",
                isinstance(got, int), f"got {hexcode(got)}")

    with c.section("operational, SYNC from python-canopen"):
        t0 = time.monotonic()
        d.nmt.state = "OPERATIONAL"
        c.check("operational (heartbeat 0x05)", heartbeat_state(hb, 1, t0, OPERATIONAL), "none")
        net.sync.start(0.01)
        t0 = time.monotonic()
        c.check("TPDO1 arrives on SYNC", wait_for(lambda: len(pdos.since(0x181, t0)) >= 40), "fewer than 40 TPDO1 in time")
        net.sync.stop()
        time.sleep(0.2)
        syncs, n1, n2 = (len(pdos.since(i, t0)) for i in (0x80, 0x181, 0x281))
        c.check("one TPDO1 (type 1) per SYNC", abs(n1 - syncs) <= 1, f"{n1} TPDO1 for {syncs} SYNCs")
        c.check("one TPDO2 (type 2) per second SYNC", abs(n2 - syncs / 2) <= 1.5, f"{n2} TPDO2 for {syncs} SYNCs")
        c.check("TPDO1 is 6 bytes (statusword + position), TPDO2 3 bytes (torque + mode display)",
                {len(b) for b in pdos.since(0x181, t0)} == {6} and {len(b) for b in pdos.since(0x281, t0)} == {3},
                f"{ {len(b) for b in pdos.since(0x181, t0)} } / { {len(b) for b in pdos.since(0x281, t0)} }")
        c.equal("python-canopen decodes TPDO1's statusword as 0x6041 by SDO", t1[0x6041].raw & 0x6F, d.sdo[0x6041].raw & 0x6F)
        c.equal("python-canopen decodes TPDO1's position as 0x6064 by SDO", t1[0x6064].raw, d.sdo[0x6064].raw)
        c.equal("TPDO2's mode display (INTEGER8) is 8", t2[0x6061].raw, 8)
        t0 = time.monotonic()
        c.check("TPDO3 (event timer 20 ms) arrives without SYNC", wait_for(lambda: len(pdos.since(0x381, t0)) >= 3),
                f"{len(pdos.since(0x381, t0))} in {TIMEOUT} s")

    with c.section("CiA 402 by canopen.profiles.p402"):
        net.sync.start(0.01)
        d.setup_402_state_machine(read_pdos=False)
        c.check("TPDO1 statusword reaches BaseNode402", wait_for(lambda: d.statusword != 0), "statusword 0")
        pos = d.sdo[0x6064].raw
        d.sdo[0x607A].raw = pos
        r1[0x607A].raw = pos
        d.op_mode = "CYCLIC SYNCHRONOUS POSITION"
        c.equal("op_mode (0x6060 by RPDO2, 0x6061 from TPDO2)", d.op_mode, "CYCLIC SYNCHRONOUS POSITION")
        c.equal("starts in SWITCH ON DISABLED", d.state, "SWITCH ON DISABLED")
        d.state = "OPERATION ENABLED"
        c.equal("BaseNode402 drives it to OPERATION ENABLED", d.state, "OPERATION ENABLED")
        c.equal("statusword by SDO agrees (0x27 in 0x6F)", d.sdo[0x6041].raw & 0x6F, 0x27)
        target = pos + 2000
        r1[0x607A].raw = target
        r1.transmit()
        c.check("CSP: the position (TPDO1) follows a target 2000 counts away (RPDO1)",
                wait_for(lambda: abs(t1[0x6064].raw - target) <= 20), f"at {t1[0x6064].raw}, target {target}")
        sw = d.statusword
        c.check("statusword bit 9 (remote) and bit 12 (CSP: following the target) set", sw & 0x1200 == 0x1200, f"0x{sw:04X}")
        d.sdo[0x605A].raw = 6  # quick stop, then stay in Quick stop active
        d.controlword = 0x02
        c.check("quick stop (0x605A = 6): QUICK STOP ACTIVE", wait_for(lambda: d.state == "QUICK STOP ACTIVE"), d.state)
        time.sleep(0.3)
        c.equal("... and it stays there", d.state, "QUICK STOP ACTIVE")
        d.state = "OPERATION ENABLED"  # transition 16
        c.equal("Enable operation from QUICK STOP ACTIVE (transition 16)", d.state, "OPERATION ENABLED")
        d.sdo[0x605A].raw = 2  # quick stop, then Switch on disabled
        d.controlword = 0x02
        c.check("quick stop (0x605A = 2): ends in SWITCH ON DISABLED by itself",
                wait_for(lambda: d.state == "SWITCH ON DISABLED"), d.state)
        d.state = "OPERATION ENABLED"
        d.state = "SWITCH ON DISABLED"
        c.equal("and back to SWITCH ON DISABLED", d.state, "SWITCH ON DISABLED")

    with c.section("EMCY"):
        d.emcy.reset()
        net.send_message(0x201, b"\x06")  # RPDO1 maps 6 bytes: one byte is a length error
        e = d.emcy.wait(EMCY_PDO_LENGTH, TIMEOUT)
        c.check("a short RPDO1: EMCY 0x8210 (PDO length) received by python-canopen", e is not None,
                f"log {[hex(x.code) for x in d.emcy.log]}")
        if e is not None:
            c.check("EMCY error register has the generic and communication bits", e.register & 0x11 == 0x11, f"0x{e.register:02X}")
            c.check("0x1001 shows the error", d.sdo[0x1001].raw & 0x11 == 0x11, f"0x{d.sdo[0x1001].raw:02X}")
            c.equal("0x1003:1 newest error is 0x8210", d.sdo[0x1003][1].raw & 0xFFFF, EMCY_PDO_LENGTH)
            c.check("statusword bit 7 (warning) while the error is active", wait_for(lambda: d.statusword & 0x80),
                    f"0x{d.statusword:04X}")
        r1[0x6040].raw = 0x00  # disable voltage: stays in SWITCH ON DISABLED
        r1.transmit()  # a whole RPDO1
        c.check("a correct RPDO1: EMCY error reset (0x0000), active list empty",
                wait_for(lambda: any(x.code == 0 for x in d.emcy.log) and not d.emcy.active),
                f"log {[hex(x.code) for x in d.emcy.log]}")
        c.equal("0x1001 error register back to 0", d.sdo[0x1001].raw, 0)
        c.check("0x1003:0 counts the error history", d.sdo[0x1003][0].raw >= 1, f"{d.sdo[0x1003][0].raw}")
        d.sdo[0x1003][0].raw = 0
        c.equal("writing 0 to 0x1003:0 clears the history", d.sdo[0x1003][0].raw, 0)

    with c.section("heartbeat consumer"):
        producer = net.send_periodic(0x700 + MASTER_ID, b"\x05", 0.05)
        d.sdo[0x1016][1].raw = MASTER_ID << 16 | 1000
        time.sleep(0.3)
        r1[0x607A].raw = d.sdo[0x6064].raw
        d.state = "OPERATION ENABLED"
        c.equal("enabled with the master's heartbeat watched", d.state, "OPERATION ENABLED")
        time.sleep(1.0)
        c.equal("heartbeat every 50 ms, consumer time 1000 ms: still enabled", d.state, "OPERATION ENABLED")
        d.emcy.reset()
        producer.stop()
        e = d.emcy.wait(EMCY_HEARTBEAT, TIMEOUT)
        c.check("master heartbeat stops: EMCY 0x8130", e is not None, f"log {[hex(x.code) for x in d.emcy.log]}")
        c.check("... and the drive is in FAULT (0x6007 = 1)", wait_for(lambda: d.state == "FAULT"), d.state)
        c.equal("0x603F error code 0x8130", d.sdo[0x603F].raw, EMCY_HEARTBEAT)
        d.sdo[0x1016][1].raw = 0
        d.TIMEOUT_RESET_FAULT = 0.5  # it waits this long for a Disable voltage to clear the fault (it does not)
        d.reset_from_fault()
        c.check("reset_from_fault: EMCY error reset (0x0000)", wait_for(lambda: any(x.code == 0 for x in d.emcy.log)),
                f"log {[hex(x.code) for x in d.emcy.log]}")
        c.equal("reset_from_fault: back to OPERATION ENABLED", d.state, "OPERATION ENABLED")
        d.state = "SWITCH ON DISABLED"
        c.equal("disabled at the end", d.state, "SWITCH ON DISABLED")
        net.sync.stop()

    with c.section("EMCY from a fault script (lindelta_simdrives --faults)"):
        n2, n3 = nodes[2], nodes[3]
        n2.emcy.reset()
        n3.emcy.reset()
        t0 = time.monotonic()
        for n in (2, 3):
            nodes[n].nmt.state = "OPERATIONAL"
            c.check(f"node {n}: operational (heartbeat 0x05)", heartbeat_state(hb, n, t0, OPERATIONAL), "none")
        net.sync.start(0.01)  # the script counts SYNCs processed while operational
        e = emcy_in_log(n2, 0x2310)
        c.check("node 2, after 30 SYNCs: EMCY 0x2310 (output current too high)", e is not None,
                f"log {[hex(x.code) for x in n2.emcy.log]}")
        if e is not None:
            c.check("node 2: error register generic + current bits", e.register & 0x03 == 0x03, f"0x{e.register:02X}")
        c.equal("node 2: FAULT by its statusword (SDO)", n2.sdo[0x6041].raw & 0x4F, 0x08)
        c.equal("node 2: 0x603F error code 0x2310", n2.sdo[0x603F].raw, 0x2310)
        e = emcy_in_log(n3, 0xFF01)  # both come in the same SYNC: look in the log, not for the next one
        c.check("node 3: warning EMCY 0xFF01 (manufacturer specific)", e is not None,
                f"log {[hex(x.code) for x in n3.emcy.log]}")
        if e is not None:
            c.check("node 3: error register generic + manufacturer bits", e.register & 0x81 == 0x81, f"0x{e.register:02X}")
        c.check("node 3: a warning, no fault (statusword bit 7, not bit 3)", n3.sdo[0x6041].raw & 0x88 == 0x80,
                f"0x{n3.sdo[0x6041].raw:04X}")
        n2.sdo[0x6040].raw = 0x00
        n2.sdo[0x6040].raw = 0x80  # fault reset: a rising edge of bit 7
        c.check("node 2: fault reset gives the EMCY error reset (0x0000)",
                wait_for(lambda: any(x.code == 0 for x in n2.emcy.log)), f"log {[hex(x.code) for x in n2.emcy.log]}")
        c.equal("node 2: SWITCH ON DISABLED after the reset", n2.sdo[0x6041].raw & 0x4F, 0x40)
        net.sync.stop()


if __name__ == "__main__":
    sys.exit(main())
