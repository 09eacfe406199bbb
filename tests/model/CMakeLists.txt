lindelta_add_test(test_model
  SOURCES test_kinematics.cpp test_dynamics.cpp test_status.cpp
  LIBS lindelta::model lindelta::trajectory lindelta_test_support)
# Replacing malloc does not mix with the sanitizers' allocator: not built there.
if(NOT LINDELTA_SANITIZE)
  lindelta_add_test(test_model_alloc
    SOURCES test_alloc.cpp
    LIBS lindelta::model lindelta::trajectory lindelta_count_allocations
    LABELS nosan)
  target_compile_definitions(test_model_alloc PRIVATE EIGEN_RUNTIME_NO_MALLOC)
endif()
