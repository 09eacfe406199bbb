# Fault script for lindelta_simdrives in the python-canopen interop test
# (tests/interop/canopen_master_vs_simdrives.py): faults on nodes 2 and 3,
# counted in SYNCs each has processed while operational, which happens only
# in the test's last section.
faults:
  - {cycle: 30, node: 2, fault: emcy, code: 0x2310}
  - {cycle: 30, node: 3, fault: warning, code: 0xFF01}
