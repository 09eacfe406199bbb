# Needs a real kernel vcan0: run by tools/vcan/run-tests.sh (natively or in a qemu guest).
lindelta_add_test(vcan_smoke_test SOURCES vcan_smoke_test.cpp LABELS vcan)
