// V of a job file through the installed libraries: `consumer JOB.toml` prints V (m/s).
#include <cstdio>

#include "core/model.hpp"
#include "core/speed_limit.hpp"
#include "io/job.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const pw::Job job = pw::load_job(argv[1]);
  const pw::SpeedResult r = pw::max_speed(pw::make_model(job.design));
  std::printf("%.3f\n", r.V);
  return r.feasible ? 0 : 1;
}
