find_package(Threads REQUIRED)
find_package(fmt REQUIRED)
lindelta_add_layer(rt
  SOURCES periodic.cpp latency_histogram.cpp realtime.cpp latency_summary.cpp cyclictest.cpp system_facts.cpp rt_check.cpp
  DEPS Threads::Threads
  PRIVATE_DEPS fmt::fmt
  PACKAGES Threads fmt)
