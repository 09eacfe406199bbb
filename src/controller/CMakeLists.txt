# The controller core: the master, the lifecycle and the control law of one
# robot, per cycle read / update / write (include/lindelta/controller/).
lindelta_add_layer(controller
  SOURCES controller.cpp supervision.cpp control_law.cpp lifecycle.cpp cycle_record.cpp move_stream.cpp controller_homing.cpp lifecycle_homing.cpp
  DEPS lindelta::control lindelta::canopen lindelta::rt)
