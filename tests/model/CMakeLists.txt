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
# The call-order check on Data runs in debug builds only: this test compiles the
# model's own sources without NDEBUG and checks that a wrong order aborts.
get_target_property(_model_sources lindelta_model SOURCES)
list(TRANSFORM _model_sources PREPEND ${PROJECT_SOURCE_DIR}/src/model/)
add_library(lindelta_model_checked STATIC ${_model_sources})
target_include_directories(lindelta_model_checked PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(lindelta_model_checked PUBLIC Eigen3::Eigen PRIVATE lindelta_warnings)
target_compile_options(lindelta_model_checked PRIVATE -UNDEBUG)
lindelta_add_test(test_model_stages
  SOURCES test_stages.cpp
  LIBS lindelta_model_checked)
