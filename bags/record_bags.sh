#!/bin/bash
# Records the regression bags of bags/README.md from the software-in-the-loop simulator
# (launch/sim.launch) with launch/record.launch, each on its own ROS master port so that it
# does not disturb other simulations on the machine.
#   bags/record_bags.sh WS [NAME...]     (WS: a built catkin workspace, e.g. ../pole_quad_ws)
# NAMEs: hover_30hz hover_60hz hover_100hz demo_mission lost_vision images_100hz (default all)
set -eo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
WS=$(cd "${1:?usage: record_bags.sh WS [NAME...]}" && pwd)
shift
NAMES=${*:-hover_30hz hover_60hz hover_100hz demo_mission lost_vision images_100hz}
export PATH=/usr/bin:/bin:$PATH
# shellcheck disable=SC1091
source "$WS/devel/setup.bash"
export ROS_HOME=${ROS_HOME:-$WS/ros_home}
OUT=${OUT:-$HERE}
PORT=${PORT:-$((12000 + RANDOM % 3000))}  # not 11311: other simulations may run
export ROS_MASTER_URI=http://localhost:$PORT

wait_topic() {  # topic timeout_s: the master may not be up yet
  local end=$((SECONDS + $2))
  until timeout 5 rostopic echo -n 1 "$1" > /dev/null 2>&1; do
    [ $SECONDS -lt $end ] || { echo "no $1 within $2 s" >&2; return 1; }
    sleep 1
  done
}

record() {  # name camera_rate seed mission images record_s [fault_at_s fault]
  local name=$1 rate=$2 seed=$3 mission=$4 images=$5 record_s=$6 fault_at=$7 fault=$8
  echo "=== $name: camera ${rate} Hz, seed $seed, mission $mission, images $images"
  roslaunch -p "$PORT" pole_quad sim.launch camera_rate:="$rate" seed:="$seed" \
    link_path:=/tmp/pole_quad_bags_tty_$PORT > "$OUT/.$name.sim.log" 2>&1 &
  local sim=$!
  trap 'kill -INT $sim 2> /dev/null' EXIT
  wait_topic /estimation/horizontal 90
  rm -f "$OUT/.$name"_*.bag "$OUT/.$name"_*.bag.active
  roslaunch -p "$PORT" pole_quad record.launch prefix:="$OUT/.$name" images:="$images" \
    compression:=bz2 minimal:=true > "$OUT/.$name.rec.log" 2>&1 &
  local rec=$!
  sleep 2
  local t0=$SECONDS
  if [ "$mission" = none ]; then
    sleep "$record_s"  # the pilot's hover only
  else
    rosparam load "$HERE/missions/$mission.yaml" /mission
    # WS's own binary, named by path: the bags must come from the workspace given.
    "$WS/devel/lib/pole_quad/mission" __name:=mission > "$OUT/.$name.mission.log" 2>&1 &
    local mis=$!
    if [ -n "$fault" ]; then
      sleep "$fault_at"
      rostopic pub -1 /sil_simulator/inject_fault std_msgs/String "data: '$fault'" > /dev/null
    fi
    wait "$mis" || echo "mission exited $? (see $OUT/.$name.mission.log)"
  fi
  echo "    recorded for $((SECONDS - t0)) s"
  kill -INT "$rec"
  wait "$rec" || true
  kill -INT "$sim"
  wait "$sim" || true
  trap - EXIT
  local bag
  bag=$(ls -t "$OUT/.$name"_*.bag | head -1)
  mv "$bag" "$OUT/$name.bag"
  rm -f "$OUT/.$name"_*.bag
  ls -l "$OUT/$name.bag"
}

for n in $NAMES; do
  case $n in
    hover_30hz) record hover_30hz 30 1 hover none 0 ;;
    hover_60hz) record hover_60hz 60 1 hover none 0 ;;
    hover_100hz) record hover_100hz 100 1 hover none 0 ;;
    demo_mission) record demo_mission 100 2 ../../config/missions/demo none 0 ;;
    lost_vision) record lost_vision 100 3 lost_vision none 0 17 "blank_camera 1.5" ;;
    # About a second of raw images (re-tracking tests): the pilot's hover, no mission.
    images_100hz) record images_100hz 100 4 none raw 1 ;;
    *) echo "unknown bag $n" >&2; exit 2 ;;
  esac
done
