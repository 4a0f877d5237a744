#!/usr/bin/env bash
# The main job: set up (packages, Release build), then reproduce the paper's Tables 1-3 as
# sweeps, print them beside the paper's, and draw the paper's plots and an animation of the
# robot into results/paper/, and Example 1 under tolerances (configs/questions/how-sure.toml) into
# results/questions/. Re-running regenerates those two (nothing else is touched).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${PIPEWALKER_BUILD_DIR:-$here/build}"
"$here/scripts/setup.sh"
pw="$build/bin/pipewalker"
out="$here/results/paper"
mkdir -p "$out"
cd "$here"
for t in table1 table2 table3; do
  "$pw" sweep "configs/paper/$t.toml" -o "$out/$t.h5" --force --quiet
done
status=0
/usr/bin/python3 scripts/paper_tables.py "$out" || status=$?

# Example 1 at its maximum speed, and the paper's optimum refined by NLopt.
"$pw" speed configs/paper/example1.toml
V=$("$pw" speed configs/paper/example1.toml --json | /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["V"])')
"$pw" simulate configs/paper/example1.toml --speed "$V" -o "$out/example1-step.h5" --force
if [ -f configs/paper/optimum.toml ]; then
  "$pw" optimize configs/paper/optimum.toml --from "$out/table3.h5" -o "$out/optimum.h5" --force
fi

# Which parameters matter for V over the paper's design space (Sobol indices; README).
"$pw" sensitivity configs/paper/sensitivity.toml -o "$out/sensitivity.h5" --force --quiet
"$pw" sensitivity configs/paper/sensitivity.toml -o "$out/sensitivity-walking.h5" --force --quiet \
  --set 'sensitivity.output="V_feasible"'

# How sure is V? Example 1 under manufacturing tolerances (README, configs/questions/).
"$pw" uncertainty configs/questions/how-sure.toml -o "$out/how-sure.uncertainty.h5" --force --quiet
"$pw" sensitivity configs/questions/how-sure.toml -o "$out/how-sure.sensitivity.h5" --force --quiet

# Pictures: Table 2 as a heat map, Table 3's best V against l2, Example 1's joints against the
# drive envelope (Fig. 4), its support reactions, and the robot walking.
# The plots: python3 -m pipewalker.plot, the build tree's package (the installed one is the same).
export PYTHONPATH="$build/python${PYTHONPATH:+:$PYTHONPATH}"
plot() { /usr/bin/python3 -m pipewalker.plot "$@"; }
plot heatmap "$out/table2.h5" -o "$out/table2-heatmap.png"
plot best "$out/table3.h5" -o "$out/table3-best.png"
plot envelope "$out/example1-step.h5" -o "$out/example1-envelope.png"
plot reactions "$out/example1-step.h5" -o "$out/example1-reactions.png"
plot sensitivity "$out/sensitivity.h5" -o "$out/sensitivity.png"
plot sensitivity "$out/sensitivity-walking.h5" -o "$out/sensitivity-walking.png"
mkdir -p "$here/results/questions"
plot uncertainty "$out/how-sure.uncertainty.h5" -o "$here/results/questions/how-sure.png"
plot animate "$out/example1-step.h5" -o "$out/example1-walk.gif"
plot animate "$out/example1-step.h5" -o "$out/example1-walk-small.gif" --dpi 45 --stride 3
echo "results in $out"
exit $status
