# Programs that use lindelta the way a user's own would: each links lindelta::lindelta only.
add_subdirectory(stream_moves)
add_subdirectory(embed)
