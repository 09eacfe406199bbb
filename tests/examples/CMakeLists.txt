# The examples a user copies are built and run: each exits 0 only if it did
# what it says (the move done, the drives off), so its exit status is the test.
if(TARGET embed)
  add_test(NAME example_embed COMMAND embed)
  set_tests_properties(example_embed PROPERTIES TIMEOUT 60)
endif()
if(TARGET stream_moves)
  add_test(NAME example_stream_moves COMMAND stream_moves --cycles 3 --no-pace)
  add_test(NAME example_stream_moves_jerk_limited COMMAND stream_moves --cycles 2 --jerk-limited --no-pace)
  set_tests_properties(example_stream_moves example_stream_moves_jerk_limited PROPERTIES TIMEOUT 120)
endif()
