// pipewalker/io/file_verify.hpp — every stored byte of a file checked against its checksum.
//
// Every chunked dataset pipewalker writes ends its filter pipeline with Fletcher32. This reads
// each chunk as stored (H5Dread_chunk: no decompression) and checks its checksum, that every
// chunk of the dataset is there and that no filter was skipped for it (but deflate for a chunk
// stored raw, at its raw size, as HDF5 does for one that does not shrink): damage anywhere (the
// trajectories, the sensitivity indices, a coordinate) is found, whatever the reader then uses.
#pragma once

#include <functional>
#include <string>

#include "io/hdf5.hpp"

namespace pw {

// Checks every dataset of `file` (recursively) but those `skip` names (their path without the
// leading '/', e.g. "trajectories/q"); throws std::runtime_error naming the dataset and chunk.
void verify_every_chunk(hid_t file, const std::function<bool(const std::string& name)>& skip = nullptr);

}  // namespace pw
