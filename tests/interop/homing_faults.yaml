# Fault script for lindelta_simdrives in the python-canopen homing test
# (tests/interop/canopen_homing_vs_simdrives.py): node 3's homing never
# reports "attained" (statusword bit 12), from shortly after power-on on.
faults:
  - {at: 0.5, node: 3, fault: homing_no_bit12}
