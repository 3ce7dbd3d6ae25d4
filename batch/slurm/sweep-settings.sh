# A sweep folder's settings, read as data (sourced by nurbs-sweep, shard.sbatch, merge.sbatch).
# DIR/sweep.conf holds key=value lines, DIR/sweep.args the command's arguments NUL-separated;
# neither is ever sourced or evaluated, so a folder someone else wrote cannot run its code
# through them (test: batch/slurm/tests/hostile-sweeps).

sweep_die() { echo "nurbs-sweep: $*" >&2; exit 2; }

# must_match WHAT VALUE REGEX MEANING: one line and exit 2 unless VALUE matches REGEX.
must_match() {
  [[ "$2" =~ $3 ]] || sweep_die "$1 '${2:0:60}' is not $4"
}

# read_sweep_settings DIR: sets shards bin cpus mem time_limit partition, each checked.
read_sweep_settings() {
  local dir=$1 conf=$1/sweep.conf line key value row=0
  [ -f "$conf" ] || sweep_die "$dir holds no sweep (no sweep.conf)"
  shards="" bin="" cpus="" mem="" time_limit="" partition=""
  local seen=" "
  while IFS= read -r line || [ -n "$line" ]; do
    row=$((row + 1))
    [ "$row" -le 16 ] || sweep_die "$conf: more than 16 lines (a sweep has 6 settings)"
    key=${line%%=*} value=${line#*=}
    [ "$key" != "$line" ] || sweep_die "$conf: line $row '${line:0:60}' is not key=value"
    case "$key" in
      shards) must_match "$conf: shards" "$value" '^[1-9][0-9]{0,6}$' "a whole number from 1 to 9999999" ;;
      cpus) must_match "$conf: cpus" "$value" '^[1-9][0-9]{0,4}$' "a whole number from 1 to 99999" ;;
      mem) must_match "$conf: mem" "$value" '^[1-9][0-9]{0,8}[KMGT]?$' "Slurm's memory size (1G, 500M)" ;;
      time_limit) must_match "$conf: time_limit" "$value" '^[0-9:-]{0,16}$' "Slurm's time (1:00:00, 2-0)" ;;
      partition) must_match "$conf: partition" "$value" '^[A-Za-z0-9_.,-]{0,64}$' "a partition name" ;;
      bin) [[ "$value" == /* && -d "$value" ]] ||
        sweep_die "$conf: bin '${value:0:60}' is not an absolute path to a folder" ;;
      *) sweep_die "$conf: line $row: unknown setting '${key:0:60}' (shards, bin, cpus, mem, time_limit, partition)" ;;
    esac
    [[ "$seen" != *" $key "* ]] || sweep_die "$conf: $key given twice"
    seen+="$key "
    printf -v "$key" '%s' "$value"
  done < "$conf"
  for key in shards bin cpus mem; do
    [[ "$seen" == *" $key "* ]] || sweep_die "$conf: no $key setting"
  done
}

# read_sweep_command DIR: sets the array cmd (the tool's name, then its arguments).
read_sweep_command() {
  local args=$1/sweep.args
  [ -f "$args" ] || sweep_die "$1 holds no sweep command (no sweep.args)"
  [ "$(stat -c %s "$args")" -le 1048576 ] || sweep_die "$args: over 1 MiB of arguments"
  mapfile -d '' cmd < "$args"
  [ ${#cmd[@]} -ge 1 ] || sweep_die "$args: no command"
  case "${cmd[0]}" in nurbs-stress|nurbs-verify) ;;
    *) sweep_die "$args: the command '${cmd[0]:0:60}' is not nurbs-stress or nurbs-verify" ;;
  esac
}

# require_own_sweep DIR: refuses to run programs a sweep folder names unless you own its settings
# and nobody else can change them (as ssh treats its configuration).
require_own_sweep() {
  local f mode
  for f in "$1/sweep.conf" "$1/sweep.args"; do
    [ -O "$f" ] || sweep_die "$f belongs to someone else: copy the folder, or run it as its owner"
    mode=$(stat -c %a "$f")
    (( (8#$mode & 8#022) == 0 )) || sweep_die "$f is writable by others (mode $mode): chmod go-w it"
  done
}
