// pipewalker/io/uncertainty_file.cpp — the /uncertainty group, through the one HDF5 layer
// (io/hdf5.hpp); see io/uncertainty_file.hpp and io/HDF5_LAYOUT.md.
#include "io/uncertainty_file.hpp"

#include <algorithm>
#include <stdexcept>

#include "io/file_attributes.hpp"
#include "io/job.hpp"

namespace pw {
void write_uncertainty_group(hid_t loc, const UncertaintyTable& t) {
  h5::Handle g = h5::create_group(loc, "uncertainty");
  auto over = [&](const h5::Handle& scale, const std::string& name, const std::vector<double>& v, std::size_t n,
                  std::string_view units, std::string_view long_name) {
    if (v.size() != n) throw std::logic_error("uncertainty column " + name + " has the wrong length");
    h5::Handle ds = h5::write_dataset<double>(g, name, {hsize_t(n)}, v.data(), units, long_name);
    h5::attach(ds, scale, 0);
  };
  const std::string& yu = t.output_units;
  // statistic: P_walk (1), mean and std (the output's unit): units per row in units_of_statistic.
  h5::Handle stat = h5::write_string_coordinate(g, "statistic", t.statistic, "estimated statistic of the output");
  const std::size_t ns = t.statistic.size();
  over(stat, "statistic_value", t.statistic_value, ns, "1", "estimate (unit: line k of units_of_statistic)");
  over(stat, "statistic_lower", t.statistic_lower, ns, "1", "lower end of its confidence interval");
  over(stat, "statistic_upper", t.statistic_upper, ns, "1", "upper end of its confidence interval");
  h5::set_attr(g, "units_of_statistic", "1\n" + yu + "\n" + yu);
  h5::Handle q = h5::write_coordinate<double>(g, "quantile", t.quantile, "1", "quantile level p");
  const std::size_t nq = t.quantile.size();
  over(q, "quantile_value", t.quantile_value, nq, yu, "p-quantile of the output (type 7, linear)");
  over(q, "quantile_lower", t.quantile_lower, nq, yu, "lower end of its interval (exact bootstrap of the order statistic)");
  over(q, "quantile_upper", t.quantile_upper, nq, yu, "upper end of its interval (exact bootstrap of the order statistic)");
  h5::Handle th = h5::write_coordinate<double>(g, "threshold", t.threshold, yu, "threshold t of the output");
  const std::size_t nt = t.threshold.size();
  over(th, "exceedance", t.exceedance, nt, "1", "P(output >= t)");
  over(th, "exceedance_lower", t.exceedance_lower, nt, "1", "lower end of its interval (Wilson)");
  over(th, "exceedance_upper", t.exceedance_upper, nt, "1", "upper end of its interval (Wilson)");
  h5::Handle par = h5::write_string_coordinate(g, "parameter", t.keys, "parameter key (core/parameters.hpp)");
  const std::size_t d = t.keys.size();
  over(par, "failing_ks", t.failing_ks, d, "1",
       "Kolmogorov-Smirnov distance of the parameter between designs that cannot walk and designs that do");
  over(par, "failing_critical", t.failing_critical, d, "1", "the distance a real difference exceeds at the confidence level");
  over(par, "failing_lower", t.failing_lower, d, "1", "5 % quantile of the parameter over the designs that cannot walk (unit: units_of_parameter)");
  over(par, "failing_upper", t.failing_upper, d, "1", "95 % quantile of the parameter over the designs that cannot walk (unit: units_of_parameter)");
  over(par, "failing_share", t.failing_share, d, "1", "share of all designs with the parameter in [failing_lower, failing_upper]");
  over(par, "failing_median_unit", t.failing_median_unit, d, "1",
       "median probability level F(x) of the parameter over the designs that cannot walk (0.5: like all designs)");
  h5::set_attr(g, "units_of_parameter", join_lines(t.units));
  write_study_header(g, t);
  h5::set_attr(g, "output_description", t.output_description);
  h5::set_attr<std::uint64_t>(g, "walking", t.walking);
}

UncertaintyTable read_uncertainty_group(const std::string& path) {
  auto f = h5::try_open_file(path);
  if (!f) throw InputError("'" + path + "' is not a readable HDF5 file");
  if (!h5::exists(*f, "uncertainty"))
    throw InputError("'" + path + "' has no /uncertainty group (not a file of `pipewalker uncertainty`)");
  try {
    h5::Handle g = h5::open_group(*f, "uncertainty");
    UncertaintyTable t;
    auto s = [&](const char* name) { return h5::get_attr_string(g, name).value_or(""); };
    auto u = [&](const char* name) { return h5::get_attr<std::uint64_t>(g, name).value_or(0); };
    read_study_header(g, t);
    t.output_description = s("output_description");
    t.walking = u("walking");
    t.units = split_lines(s("units_of_parameter"));
    t.statistic = h5::read_strings(g, "statistic");
    t.keys = h5::read_strings(g, "parameter");
    auto col = [&](const char* name, std::size_t n) {
      std::vector<double> v = h5::read_all<double>(g, name);
      if (v.size() != n) throw InputError("'" + path + "': /uncertainty/" + name + " has the wrong length");
      return v;
    };
    t.quantile = h5::read_all<double>(g, "quantile");
    t.threshold = h5::read_all<double>(g, "threshold");
    const std::size_t ns = t.statistic.size(), nq = t.quantile.size(), nt = t.threshold.size(), d = t.keys.size();
    t.statistic_value = col("statistic_value", ns);
    t.statistic_lower = col("statistic_lower", ns);
    t.statistic_upper = col("statistic_upper", ns);
    t.quantile_value = col("quantile_value", nq);
    t.quantile_lower = col("quantile_lower", nq);
    t.quantile_upper = col("quantile_upper", nq);
    t.exceedance = col("exceedance", nt);
    t.exceedance_lower = col("exceedance_lower", nt);
    t.exceedance_upper = col("exceedance_upper", nt);
    t.failing_ks = col("failing_ks", d);
    t.failing_critical = col("failing_critical", d);
    t.failing_lower = col("failing_lower", d);
    t.failing_upper = col("failing_upper", d);
    t.failing_share = col("failing_share", d);
    t.failing_median_unit = col("failing_median_unit", d);
    return t;
  } catch (const h5::H5Error& e) {
    throw InputError("'" + path + "': damaged /uncertainty group: " + e.what());
  }
}

std::optional<std::string> read_design_set(const std::string& path) {
  auto f = h5::try_open_file(path);
  if (!f) return std::nullopt;
  try {
    return h5::get_attr_string(*f, "design_set");
  } catch (const h5::H5Error&) {
    return std::nullopt;
  }
}

}  // namespace pw
