# Trajectory output: HDF5 chunks encoded in worker threads (io/hdf5_chunk_codec) and stored by
# direct chunk write (final files, and the step arrays of shard files).
pipewalker_add_test(trajectory_io_tests
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/hdf5_chunk_codec_test.cpp ${CMAKE_CURRENT_LIST_DIR}/stacked_chunks_test.cpp
          ${CMAKE_CURRENT_LIST_DIR}/partial_steps_test.cpp
  LIBS pipewalker::io)

# trajectories = "all" end to end: simulate equality, resume after SIGKILL, shards, options.
if(TARGET pipewalker)
  pipewalker_add_test(trajectory_cli_tests
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/trajectory_cli_test.cpp
    LIBS pipewalker::hdf5)
  add_dependencies(trajectory_cli_tests pipewalker)
endif()
