// pipewalker/io/file_verify.cpp — see io/file_verify.hpp.
#include "io/file_verify.hpp"

#include <stdexcept>
#include <vector>

#include "io/hdf5_chunk_codec.hpp"

namespace pw {
namespace {

std::string offset_text(const std::vector<hsize_t>& offset) {
  std::string s;
  for (auto o : offset) s += (s.empty() ? "" : ", ") + std::to_string(o);
  return "[" + s + "]";
}

void verify_dataset(hid_t file, const std::string& name, std::vector<std::uint8_t>& buf) {
  h5::Handle ds(H5Dopen2(file, name.c_str(), H5P_DEFAULT), "open dataset " + name);
  h5::Handle dcpl(H5Dget_create_plist(ds), "get the creation properties of " + name);
  if (H5Pget_layout(dcpl) != H5D_CHUNKED) return;  // scalars: no chunks, no checksum (none written)
  {
    h5::Handle type(H5Dget_type(ds), "get the type of " + name);
    if (H5Tget_class(type) == H5T_STRING && H5Tis_variable_str(type) > 0) {  // words: their own checksum
      const auto stored = h5::get_attr<std::uint32_t>(ds, h5::kStringsChecksum);
      if (!stored) throw std::runtime_error("dataset " + name + " carries no checksum of its words");
      std::vector<std::string> words;
      try {
        words = h5::read_strings(file, name);
      } catch (const std::exception&) {
        throw std::runtime_error("dataset " + name + ": its words cannot be read");
      }
      if (h5::strings_checksum(words) != *stored)
        throw std::runtime_error("dataset " + name + ": its words fail their checksum");
      return;
    }
  }
  const int nf = H5Pget_nfilters(dcpl);
  if (nf <= 0 || H5Pget_filter2(dcpl, unsigned(nf - 1), nullptr, nullptr, nullptr, 0, nullptr, nullptr) != H5Z_FILTER_FLETCHER32)
    throw std::runtime_error("dataset " + name + " carries no Fletcher32 checksum");
  const std::vector<hsize_t> dims = h5::shape(ds);
  std::vector<hsize_t> chunk(dims.size());
  if (H5Pget_chunk(dcpl, int(chunk.size()), chunk.data()) != int(dims.size()))
    throw std::runtime_error("dataset " + name + ": unreadable chunk layout");
  for (auto d : dims)
    if (d == 0) return;
  // The one filter that may skip itself for a chunk: deflate, when the chunk did not shrink
  // (the chunk is then stored raw: its size says so). Any other mask is damage.
  std::uint32_t deflate_bit = 0;
  for (int i = 0; i < nf; ++i)
    if (H5Pget_filter2(dcpl, unsigned(i), nullptr, nullptr, nullptr, 0, nullptr, nullptr) == H5Z_FILTER_DEFLATE)
      deflate_bit = 1u << unsigned(i);
  h5::Handle type(H5Dget_type(ds), "get the type of " + name);
  hsize_t raw = H5Tget_size(type);
  for (auto c : chunk) raw *= c;
  std::vector<hsize_t> offset(dims.size(), 0);
  while (true) {
    hsize_t size = 0;
    if (H5Dget_chunk_storage_size(ds, offset.data(), &size) < 0 || size < 4)
      throw std::runtime_error("dataset " + name + ": chunk at " + offset_text(offset) + " is missing");
    if (size > raw + raw / 500 + 64)  // deflate's worst case is ceil(1.001 raw) + 12, plus the checksum
      throw std::runtime_error("dataset " + name + ": the chunk at " + offset_text(offset) + " claims " +
                               std::to_string(size) + " bytes, more than its " + std::to_string(raw) + " raw bytes allow");
    buf.resize(std::size_t(size));
    std::uint32_t mask = 0;
    if (H5Dread_chunk(ds, H5P_DEFAULT, offset.data(), &mask, buf.data()) < 0)
      throw std::runtime_error("dataset " + name + ": cannot read the chunk at " + offset_text(offset));
    if (mask != 0 && !(mask == deflate_bit && size == raw + 4))
      throw std::runtime_error("dataset " + name + ": the chunk at " + offset_text(offset) + " skips a filter (mask " +
                               std::to_string(mask) + ")");
    if (!chunk_checksum_ok(buf))
      throw std::runtime_error("dataset " + name + ": the chunk at " + offset_text(offset) + " fails its Fletcher32 checksum");
    std::size_t k = dims.size();  // next chunk, C order
    while (k-- > 0) {
      offset[k] += chunk[k];
      if (offset[k] < dims[k]) break;
      offset[k] = 0;
    }
    if (k == std::size_t(-1)) return;
  }
}

}  // namespace

void verify_every_chunk(hid_t file, const std::function<bool(const std::string&)>& skip) {
  struct Visit {
    std::vector<std::string> names;
  } v;
  auto cb = [](hid_t, const char* name, const H5O_info_t* info, void* data) -> herr_t {
    if (info->type == H5O_TYPE_DATASET) static_cast<Visit*>(data)->names.emplace_back(name);
    return 0;
  };
  h5::check(H5Ovisit2(file, H5_INDEX_NAME, H5_ITER_INC, cb, &v, H5O_INFO_BASIC), "list the datasets");
  std::vector<std::uint8_t> buf;
  for (const auto& name : v.names)
    if (!skip || !skip(name)) verify_dataset(file, name, buf);
}

}  // namespace pw
