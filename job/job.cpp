// pipewalker/job/job.cpp — see job/job.hpp.
#include "job/job.hpp"

#include "core/parameters.hpp"

namespace pw {

const Definition* DefineSpec::definition_of(std::string_view key) const {
  for (const auto& d : derived)
    if (keys_overlap(d.key, key)) return &d;
  return nullptr;
}

bool DefineSpec::declares(std::string_view key) const {
  for (const auto& v : variables)
    if (v == key) return true;
  for (const auto& d : derived)
    if (d.key == key) return true;
  return false;
}

void refuse_overrides_of_axes(const Job& job) {
  // A sensitivity or uncertainty study varies its parameters: a --set of one would be ignored.
  const std::vector<BoundedParameter>* study = job.study == Study::Sensitivity   ? &job.sensitivity.parameters
                                               : job.study == Study::Uncertainty ? &job.uncertainty.parameters
                                                                                 : nullptr;
  if (study) {
    for (const auto& o : job.overrides) {
      std::string key = o.substr(0, o.find('='));
      const auto b = key.find_first_not_of(" \t"), e = key.find_last_not_of(" \t");
      key = b == std::string::npos ? std::string() : key.substr(b, e - b + 1);
      for (const auto& p : *study)
        if (keys_overlap(key, p.key))
          throw InputError("--set " + key + ": '" + p.key + "' is a [" + std::string(word(job.study)) + "] parameter of " +
                           job.path + " (every design takes its value from the study, so the --set would be ignored)");
    }
    return;
  }
  for (const auto& o : job.overrides) {
    const std::string key = [&] {
      std::string k = o.substr(0, o.find('='));
      const auto b = k.find_first_not_of(" \t"), e = k.find_last_not_of(" \t");
      return b == std::string::npos ? std::string() : k.substr(b, e - b + 1);
    }();
    for (const auto& a : job.sweep.axes)
      if (keys_overlap(key, a.key))
        throw InputError("--set " + key + ": '" + a.key + "' is a [sweep] axis of " + job.path +
                         " (every design takes its value from the axis, so the --set would be ignored); drop "
                         "the --set, or replace the axes with --set 'sweep.axes=[...]'");
  }
  // The same for the other ways a sweep varies a key: zipped axes, sampled axes, point lists.
  std::vector<std::string> varied;
  for (const auto& a : job.sweep.zip) varied.push_back(a.key);
  for (const auto& b : job.sweep.bounded) varied.push_back(b.key);
  if (job.sweep.points) varied.insert(varied.end(), job.sweep.points->keys.begin(), job.sweep.points->keys.end());
  for (const auto& o : job.overrides) {
    std::string key = o.substr(0, o.find('='));
    const auto b = key.find_first_not_of(" 	"), e = key.find_last_not_of(" 	");
    key = b == std::string::npos ? std::string() : key.substr(b, e - b + 1);
    for (const auto& v : varied)
      if (keys_overlap(key, v))
        throw InputError("--set " + key + ": '" + v + "' is varied by the [sweep] of " + job.path +
                         " (every design takes its value from the sweep, so the --set would be ignored)");
  }
}

}  // namespace pw
