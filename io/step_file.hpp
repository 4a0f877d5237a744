// pipewalker/io/step_file.hpp — HDF5 output common to every command (io/HDF5_LAYOUT.md).
//
// write_step: one step's trajectories into a group. write_common_attributes: the root attributes
// of every file. write_file_atomically: create a file under a temporary name and rename it into
// place. The small attribute/dataset/dimension-scale helpers below are for the other writers
// (sweep, optimize), so that every file follows the same conventions (units, description).
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <H5Cpp.h>

#include "core/model.hpp"
#include "core/step.hpp"
#include "io/job.hpp"

namespace pw {

// The step datasets and group attributes of io/HDF5_LAYOUT.md ("A step") in `group`.
void write_step(H5::Group& group, const Model& model, const StepTrajectory& step);

// `design.<key>` for every key of core/parameters.hpp (whole-array keys as 4-element arrays),
// the derived `design.h`, `design.lift`, `design.a2`, `design.b2`, `design.I2`, and the solver's
// string settings (`design.solver.kappa`, `design.solver.mode`, `design.gait.lift_rule`).
void write_design_attributes(H5::H5Object& object, const Model& model);

// Root attributes of every file: pipewalker_version, kind, job_text, job_path, job_overrides,
// job_fingerprint (16 hex digits), created_utc.
void write_common_attributes(H5::H5File& file, std::string_view kind, const Job& job);

// A whole "step" file (what `pipewalker simulate` writes): the common attributes and the step
// at the root, atomically (refuses an existing `path` unless force).
void write_step_file(const std::string& path, bool force, const Job& job, const Model& model, const StepTrajectory& step);

// Creates `path + ".part-<pid>"`, calls fill, closes and renames it to `path`. Refuses an
// existing `path` unless force (InputError); removes the partial file if anything throws.
// HDF5 C++ exceptions (not std::exception) are rethrown as std::runtime_error.
void write_file_atomically(const std::string& path, bool force, const std::function<void(H5::H5File&)>& fill);

// Makes a finished file `tmp` durable and moves it to `path`: fsync, rename, fsync the directory.
void commit_file(const std::string& tmp, const std::string& path);

// --- helpers ----------------------------------------------------------------------------------

// Attributes (an existing one of the same name is replaced). Strings are variable-length UTF-8.
void set_string_attribute(H5::H5Object& object, const std::string& name, std::string_view value);
void set_double_attribute(H5::H5Object& object, const std::string& name, double value);
void set_int_attribute(H5::H5Object& object, const std::string& name, std::int64_t value);
void set_double_array_attribute(H5::H5Object& object, const std::string& name, std::span<const double> values);
void set_int_array_attribute(H5::H5Object& object, const std::string& name, std::span<const std::int64_t> values);

// A dataset of `dims` from contiguous row-major `data`, with `units` and `description`.
// Element types: double, float, int8/16/32/64, uint8/16/32/64.
template <class T>
H5::DataSet write_dataset(H5::Group& group, const std::string& name, const std::vector<hsize_t>& dims,
                          const T* data, std::string_view units, std::string_view description,
                          const H5::DSetCreatPropList& plist = H5::DSetCreatPropList::DEFAULT);

// A 1-D coordinate: a dataset made a dimension scale named `name` (H5DSset_scale).
template <class T>
H5::DataSet write_coordinate(H5::Group& group, const std::string& name, std::span<const T> values,
                             std::string_view units, std::string_view description);

// Attaches coordinate `scale` to dimension `dim` of `dataset` (H5DSattach_scale).
void attach_scale(const H5::DataSet& dataset, const H5::DataSet& scale, unsigned dim);

// Attaches scales[k] to dimension k for every k.
void attach_scales(const H5::DataSet& dataset, std::initializer_list<const H5::DataSet*> scales);

// The HDF5 file type (little-endian, fixed width) and memory type for T.
template <class T>
const H5::PredType& h5_file_type();
template <class T>
const H5::PredType& h5_mem_type();

}  // namespace pw
