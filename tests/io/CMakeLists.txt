# io: job files, the key table, HDF5 files (the field table against io/HDF5_LAYOUT.md, chunk
# codecs, partial files), output safety and the fingerprint.
pipewalker_add_test(io_tests
  SOURCES
    job_test.cpp
    job_keys_test.cpp
    study_keys_test.cpp
    study_key_readers_test.cpp
    points_csv_test.cpp
    key_table_test.cpp
    scenario_keys_test.cpp
    step_file_test.cpp
    sweep_fields_test.cpp
    hdf5_chunk_codec_test.cpp
    stacked_chunks_test.cpp
    partial_steps_test.cpp
    output_safety_test.cpp
    toml_read_test.cpp
    sensitivity_file_test.cpp
  LIBS pipewalker::io)
# configure_heap sets malloc for the whole process: a binary of its own; not in a sanitizer build,
# whose allocator replaces glibc's heap.
if(NOT PIPEWALKER_SANITIZE)
  pipewalker_add_test(heap_tests SOURCES large_buffer_test.cpp LIBS pipewalker::io)
endif()
