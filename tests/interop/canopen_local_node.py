#!/usr/bin/env python3
"""A python-canopen LocalNode (object dictionary from local_node.eds) on a
SocketCAN bus, for lindelta's master to talk to: it boots (boot-up message),
goes operational with its heartbeat running, serves SDO until the master
writes 1 to 0x2010, then checks on its own side what the master wrote and
which NMT state the master left it in. Exit status 1 if any of that is wrong.

  canopen_local_node.py --eds local_node.eds [--interface vcan0] [--node 5]
"""
import argparse
import os
import sys
import threading

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import canopen  # noqa: E402

from interop_common import Bus, Checks  # noqa: E402

# What tests/interop/lindelta_master_vs_canopen.cpp writes.
EXPECTED = {
    0x2000: (0xA5C30F01).to_bytes(4, "little"),
    0x2004: (-123456).to_bytes(4, "little", signed=True),
    0x2001: b"written by lindelta's SDO client, segmented",
    0x2002: bytes(range(100)),
}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--eds", required=True)
    ap.add_argument("--interface", default="vcan0")
    ap.add_argument("--node", type=int, default=5)
    ap.add_argument("--timeout", type=float, default=120.0)
    args = ap.parse_args()
    c = Checks("python-canopen LocalNode served lindelta's master")

    net = canopen.Network(Bus(channel=args.interface))
    net.connect()
    node = canopen.LocalNode(args.node, args.eds)
    net.add_node(node)
    done = threading.Event()

    def on_write(index, subindex, od, data):
        if index == 0x2010 and data[:1] == b"\x01":
            done.set()
    node.add_write_callback(on_write)

    node.nmt.send_command(0x81)  # reset node: boot-up message
    node.nmt.send_command(0x80)  # pre-operational: heartbeat every 0x1017 ms
    node.nmt.send_command(0x01)  # operational
    print(f"local node {args.node}: operational on {args.interface}", flush=True)

    c.check("the master wrote 0x2010 = 1 (its last step)", done.wait(args.timeout), f"not within {args.timeout} s")
    for index, want in EXPECTED.items():
        got = node.data_store.get(index, {}).get(0)
        c.check(f"0x{index:04X} holds what the master wrote", got == want, f"got {got!r}, want {want!r}")
    c.equal("the master's release() left it pre-operational (NMT 0x80)", node.nmt.state, "PRE-OPERATIONAL")
    node.nmt.stop_heartbeat()
    net.disconnect()
    return c.summary()


if __name__ == "__main__":
    sys.exit(main())
