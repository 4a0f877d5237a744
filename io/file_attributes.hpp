// pipewalker/io/file_attributes.hpp — the attributes of pipewalker's files, as data.
//
// One list per object: the root of every file (CF's Conventions, title, history, source,
// references, then the job), a per-design field (units, long_name, flags, _FillValue), a step
// array, a parameter key's coordinate, a step's design. The writers write these lists
// (write_attributes); the Python module hands the same lists to xarray without a file in between,
// so a Dataset from pw.speed_many or pw.simulate carries what the files carry.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "core/model.hpp"
#include "core/step.hpp"
#include "io/hdf5.hpp"
#include "io/sweep_fields.hpp"
#include "job/fingerprint.hpp"
#include "job/job.hpp"

namespace pw {

// A list as one string attribute, its items separated by newlines (axes, variables, units,
// distributions, notes, ...): join_lines writes it, split_lines reads it back ("" is no item).
std::string join_lines(const std::vector<std::string>& items);
std::vector<std::string> split_lines(const std::string& text);

// A value as stored: strings variable-length UTF-8; numbers and arrays of the types listed (an
// attribute tied to a dataset, flag_values or _FillValue, has the dataset's type).
using AttributeValue = std::variant<std::string, double, std::int32_t, std::int64_t, std::uint64_t, std::vector<double>,
                                    std::vector<std::int8_t>, std::vector<std::uint8_t>>;
struct Attribute {
  std::string name;
  AttributeValue value;
};
using Attributes = std::vector<Attribute>;

// Writes every attribute of the list on `object` (an existing one of the same name is replaced).
void write_attributes(hid_t object, const Attributes& attributes);

// The command recorded in the files' `history`: the executable sets its command line, the Python
// module the call it runs. Empty until set ("pipewalker" is written then).
void set_invocation(std::string command);
std::string invocation();
// argv as one shell-quoted line (words with spaces or quotes in single quotes).
std::string command_line(int argc, const char* const* argv);

// The reference every file cites (the paper: docs/PAPER.md), and `source`.
std::string_view paper_reference();
std::string source_attribute();

// Root attributes of every file (io/HDF5_LAYOUT.md): Conventions ("CF-1.10"), title (the job's,
// else "pipewalker <kind> of <job file>"), history ("<UTC time>: <invocation>"), source
// ("pipewalker <version>"), references (the paper), then pipewalker_version, instruction_set
// (as handed over, the builds that computed the results; empty: this build's), kind, job_text,
// job_path, job_overrides, job_fingerprint, job_resolved, format_version, created_utc.
// `fingerprint`: the job's resolved fingerprint when the caller has it (a sweep computes it once,
// not once per chunk file: for a long point list its text is O(n) to build).
Attributes common_attributes(std::string_view kind, const Job& job, std::string_view instruction_set = {},
                             const JobFingerprint* fingerprint = nullptr);

// `design.<key>` for every key of core/parameters.hpp (whole-array keys as 4-element arrays), the
// derived `design.h`, `design.lift`, `design.a2`, `design.b2`, `design.I2`, and the solver's string
// settings (`design.solver.kappa`, `design.solver.mode`, `design.gait.lift_rule`).
Attributes design_attributes(const Model& model);

// A step's group attributes: speed, period, step_length, then design_attributes.
Attributes step_attributes(const Model& model, const StepTrajectory& step);

// A per-design field of io/sweep_fields.hpp: units, long_name, flag_values (of the field's type)
// and flag_meanings for codes, _FillValue NaN for the fields where NaN means "no value" (V,
// V_exact, binding_phase).
Attributes field_attributes(const DesignFieldInfo& field);
const DesignFieldInfo& design_field(std::string_view name);  // throws std::logic_error if unknown

// A step array of io/sweep_fields.hpp: units, long_name, coordinates "t" (all but t itself), and
// for `supporting` flag_values (uint8) 0, 1 with flag_meanings "swing support".
Attributes step_array_attributes(const StepArrayInfo& array);

// The coordinate of a parameter key: its units and long_name (core/parameters.hpp).
Attributes key_attributes(std::string_view key);

// The per-design fields of a sweep of at least this many designs are compressed (shuffle +
// deflate level 1): more than one 64 KiB chunk of V.
inline constexpr std::uint64_t kCompressFieldsFrom = 8192;

// A per-design field `name` of type T over `dims`: chunked and checksummed (io/hdf5.hpp),
// compressed from kCompressFieldsFrom designs (unless `compress` is false), chunked as `chunk`
// (empty: about 64 KiB chunks), its fill value NaN where its _FillValue says so,
// with field_attributes.
template <class T>
h5::Handle create_field(hid_t loc, std::string_view name, const std::vector<hsize_t>& dims, bool compress = true,
                        std::vector<hsize_t> chunk = {});

}  // namespace pw
