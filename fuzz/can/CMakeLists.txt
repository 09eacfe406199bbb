# Frame decoders (master dispatch, EMCY, error frames, candump parser), the SDO
# client state machine and the simulated drive's SDO server / NMT / PDO handling.
lindelta_add_fuzzer(canopen_frames_fuzzer
  SOURCES canopen_frames_fuzzer.cpp
  LIBS lindelta::canopen lindelta::sim
  SECONDS 20
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
