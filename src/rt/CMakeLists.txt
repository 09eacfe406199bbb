find_package(Threads REQUIRED)
lindelta_add_layer(rt
  SOURCES periodic.cpp latency_histogram.cpp realtime.cpp
  DEPS Threads::Threads)
