#!/usr/bin/env bash
# The layering of the README's Layout section, in the sources: nothing below
# the app includes the app's headers; kinematics, stats and protocol include
# neither MuJoCo nor OpenCV; vision includes no MuJoCo; config no MuJoCo and
# no serial code; stream and panel no GL, MuJoCo or trial code; only cluster
# includes MPI, and trial never includes cluster; only media/codecs_module.cc
# includes OpenCV's image and video codecs (loaded on first use); nlohmann::json comes
# through core/json.h. Prints each offending line; exit 1 if there is one.
set -u
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bad=0
check() {  # $1 = folders, $2 = pattern, $3 = why
  local hits
  hits=$(grep -rnE --include='*.cc' --include='*.h' --include='*.c' "$2" $1 2>/dev/null)
  if [ -n "$hits" ]; then
    echo "layering: $3:"
    echo "$hits"
    bad=1
  fi
}
below_app=$(ls -d src/*/ | grep -v '^src/app/$')
check "$below_app" '#include "app/' "only the app includes the app"
check "src/kinematics src/stats src/protocol" '#include [<"](mujoco|opencv2)/' "kinematics, stats and protocol use neither MuJoCo nor OpenCV"
check "src/vision" '#include [<"](mujoco/|sim/)' "vision uses no MuJoCo"
check "src/config" '#include [<"](mujoco/|sim/|serial/|hil/)' "config uses no MuJoCo and no serial code"
check "src/stream src/panel" '#include [<"](mujoco/|GL/|GLFW/|opencv2/|sim/|trial/|control/)' "stream and panel use no GL, MuJoCo or trial code (the panel's window loads no OSMesa)"
check "$(ls -d src/*/ | grep -v '^src/cluster/$')" '#include [<"]mpi\.h[>"]' "only cluster uses MPI"
check "src/trial" '#include "cluster/' "the trial library knows ranks through trial/ranks.h, never MPI"
json=$(grep -rlE --include='*.cc' --include='*.h' '#include <nlohmann/json' src tests bench | grep -v '^src/core/json.h$')
if [ -n "$json" ]; then
  echo "layering: nlohmann::json is included through core/json.h (its preconditions checked in every build):"
  echo "$json"
  bad=1
fi
codecs=$(grep -rlE --include='*.cc' --include='*.h' '#include <opencv2/(imgcodecs|videoio)' src | grep -v '^src/media/codecs_module.cc$')
if [ -n "$codecs" ]; then
  echo "layering: only src/media/codecs_module.cc includes OpenCV's image and video codecs (media/codecs.h):"
  echo "$codecs"
  bad=1
fi
exit $bad
