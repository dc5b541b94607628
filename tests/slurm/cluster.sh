#!/usr/bin/env bash
# A single-node Slurm with accounting, for testing the pipeline's SLURM profile against
# a real scheduler (tests/slurm/test_slurm.py). Debian packages, no systemd, root.
#
#   tests/slurm/cluster.sh install  install what is missing (CI runs it in the background)
#   tests/slurm/cluster.sh up       install what is missing, start what is not running
#   tests/slurm/cluster.sh down     stop the daemons this script started (pid files)
#   tests/slurm/cluster.sh status   what runs; exit 0 when the node takes jobs
#   tests/slurm/cluster.sh env      SLURM_CONF for clients; the profile's two SITE values
#
# Every file lives below $LOOSEJAM_SLURM_DIR (default /tmp/loosejam-slurm): configs,
# munge key and socket, the database, spool, logs and the pid files `down` reads. Only
# /etc/slurm/slurm.conf is touched: a link to this config while the cluster is up (see
# link_config); where a real config is there, `up` refuses (exit 77). /etc/munge and
# /run are not used. Daemons and jobs inherit the caller's niceness (run it under nice
# on a busy machine).
#
# Exit status: 0 done; 77 this platform cannot run it (not root, or Slurm missing and
# no apt-get): the tests skip with the message; 1 anything else (the tests fail).
# Facts and pitfalls behind each setting: shared/spec/slurm.md.
set -euo pipefail

DIR=${LOOSEJAM_SLURM_DIR:-/tmp/loosejam-slurm}
CLUSTER=loosejam
ACCOUNT=loosejam   # for the user who runs `up`
PARTITION=debug
HOST=$(hostname -s)
PACKAGES=(munge slurmctld slurmd slurm-client slurmdbd mariadb-server)
export SLURM_CONF=$DIR/etc/slurm.conf
# slurmdbd reaches MariaDB through its socket (no TCP); the client library reads this.
export MYSQL_UNIX_PORT=$DIR/mysql/mysqld.sock

die() { echo "cluster.sh: $2" >&2; exit "$1"; }
log() { echo "cluster.sh: $*" >&2; }

# Where each daemon writes its pid: a folder its own user may write to.
pid_file() {
    case $1 in
        munged) echo "$DIR/munge/munged.pid" ;;
        mariadbd) echo "$DIR/mysql/mariadbd.pid" ;;
        *) echo "$DIR/run/$1.pid" ;;
    esac
}

# pid_of NAME: the pid in NAME's pid file if that process is alive and is NAME (a pid
# reused by another program after a crash must never be signalled).
pid_of() {
    local file pid
    file=$(pid_file "$1")
    [[ -s $file ]] || return 1
    pid=$(<"$file")
    [[ $pid =~ ^[0-9]+$ && -r /proc/$pid/comm ]] || return 1
    [[ $(</proc/"$pid"/comm) == "$1"* ]]
    echo "$pid"
}

# wait_for SECONDS WHAT COMMAND...: retry COMMAND until it succeeds or time runs out.
# A client whose daemon is not up yet can hang ~10 s per try: give each its own timeout.
wait_for() {
    local deadline=$(( SECONDS + $1 )) what=$2
    shift 2
    until "$@" >/dev/null 2>&1; do
        (( SECONDS < deadline )) || die 1 "$what did not come up in time; logs in $DIR/log"
        sleep 0.2
    done
}

install_packages() {
    # One installer at a time: `up` waits here for a background `install` to finish
    # (CI overlaps it with pip), then finds nothing missing. The lock's descriptor is
    # closed before any daemon starts (a daemon would inherit it and hold the lock).
    exec 9>"$DIR/log/install.lock"
    flock 9
    install_missing
    exec 9>&-
}

install_missing() {
    local missing=()
    for exe in munged mariadbd slurmdbd slurmctld slurmd sbatch sacct sacctmgr; do
        command -v "$exe" >/dev/null || missing+=("$exe")
    done
    (( ${#missing[@]} )) || return 0
    command -v apt-get >/dev/null \
        || die 77 "Slurm is not installed (${missing[*]} missing) and there is no apt-get"
    log "installing ${PACKAGES[*]}"
    # --no-install-recommends: the slurm-wlm metapackage path drags in ~40 plugin packages.
    # The package lists may be absent on a fresh machine: update once, then retry.
    apt-get install -y -q --no-install-recommends "${PACKAGES[@]}" >"$DIR/log/apt.log" 2>&1 \
        || { apt-get update -q >>"$DIR/log/apt.log" 2>&1 \
             && apt-get install -y -q --no-install-recommends "${PACKAGES[@]}" \
                >>"$DIR/log/apt.log" 2>&1; } \
        || die 1 "apt-get install failed; see $DIR/log/apt.log"
}

# logfile NAME USER: NAME's log, created for USER, who appends to it.
logfile() {
    [[ -e $DIR/log/$1.log ]] || install -o "$2" -g "$2" -m 0644 /dev/null "$DIR/log/$1.log"
    echo "$DIR/log/$1.log"
}

make_dirs() {
    mkdir -p "$DIR"/{etc,log,run,spool/ctld,spool/d}
    mkdir -p "$DIR"/{munge,mysql}
    # Clients (the slurm user's daemons) must reach the sockets; the key itself is 0600.
    chmod 0755 "$DIR" "$DIR"/{etc,log,run,munge,mysql}
    chown munge:munge "$DIR/munge"
    chown mysql:mysql "$DIR/mysql"
    # slurmctld and slurmdbd run as the slurm user, write their pid files and state, and
    # work in their log folder; each log file there is created for the user who writes
    # it. munged logs into its own folder: it refuses one that the slurm user owns.
    chown slurm:slurm "$DIR"/{log,run,spool/ctld}
    logfile mariadbd mysql >/dev/null
    logfile slurmdbd slurm >/dev/null
    logfile slurmctld slurm >/dev/null
    logfile slurmd root >/dev/null
}

write_configs() {
    # Node line as slurmd measures it: a configured RealMemory above the real one drains
    # the node. DefMemPerCPU = RealMemory / CPUs, or a job that asks no memory takes the
    # whole node and jobs run one at a time.
    local node cpus memory
    node=$(slurmd -C | head -n 1)
    cpus=$(sed -n 's/.* CPUs=\([0-9]*\).*/\1/p' <<<"$node")
    memory=$(sed -n 's/.* RealMemory=\([0-9]*\).*/\1/p' <<<"$node")
    [[ $cpus && $memory ]] || die 1 "cannot read the node from 'slurmd -C': $node"
    cat >"$DIR/etc/slurm.conf" <<EOF
# Written by tests/slurm/cluster.sh; regenerated by every 'up'.
ClusterName=$CLUSTER
SlurmctldHost=$HOST(127.0.0.1)
SlurmUser=slurm
AuthType=auth/munge
AuthInfo=socket=$DIR/munge/munge.socket
StateSaveLocation=$DIR/spool/ctld
SlurmdSpoolDir=$DIR/spool/d
SlurmctldPidFile=$DIR/run/slurmctld.pid
SlurmdPidFile=$DIR/run/slurmd.pid
SlurmctldLogFile=$DIR/log/slurmctld.log
SlurmdLogFile=$DIR/log/slurmd.log
# No cgroups on these machines.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
DefMemPerCPU=$(( memory / cpus ))
# The executor polls states with sacct whenever it exists: without slurmdbd, sacct
# exits 1 and Snakemake waits forever although the jobs finished.
AccountingStorageType=accounting_storage/slurmdbd
AccountingStorageHost=127.0.0.1
# Clients authenticate to slurmdbd through this munge socket, not AuthInfo's.
AccountingStoragePass=$DIR/munge/munge.socket
AccountingStoreFlags=job_comment
JobAcctGatherType=jobacct_gather/linux
# Sample every second and kill a job over its memory request, as a production cluster's
# cgroups do: the job ends FAILED, "exceeded memory limit" in its log.
JobAcctGatherFrequency=task=1
JobAcctGatherParams=OverMemoryKill
JobCompType=jobcomp/none
# squeue keeps finished jobs 10 min (the executor's fallback status command needs them).
MinJobAge=600
# A node that was down comes back by itself when its slurmd registers.
ReturnToService=2
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=$PARTITION Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF
    cat >"$DIR/etc/slurmdbd.conf" <<EOF
# Written by tests/slurm/cluster.sh; regenerated by every 'up'.
AuthType=auth/munge
AuthInfo=socket=$DIR/munge/munge.socket
DbdHost=$HOST
DbdAddr=127.0.0.1
SlurmUser=slurm
LogFile=$DIR/log/slurmdbd.log
PidFile=$DIR/run/slurmdbd.pid
StorageType=accounting_storage/mysql
StorageHost=localhost
StorageUser=slurm
StorageLoc=slurm_acct_db
EOF
    # slurmdbd refuses a config that others can read, or that its user does not own.
    chown slurm:slurm "$DIR/etc/slurmdbd.conf"
    chmod 0600 "$DIR/etc/slurmdbd.conf"
    link_config
}

# Clients inside a job must find the cluster without SLURM_CONF: the executor's job step
# drops every SLURM_* variable before its srun. So the compiled-in path links to this
# config; `down` removes the link. A config there that is not ours is left alone.
SYSTEM_CONF=/etc/slurm/slurm.conf
link_config() {
    if [[ -L $SYSTEM_CONF ]]; then
        [[ $(readlink "$SYSTEM_CONF") == "$SLURM_CONF" ]] && return 0
        # A dangling link is what a cluster.sh with another folder left behind.
        [[ -e $SYSTEM_CONF ]] || rm -f "$SYSTEM_CONF"
    fi
    [[ -e $SYSTEM_CONF ]] \
        && die 77 "$SYSTEM_CONF exists: this machine has its own Slurm; not touching it"
    mkdir -p "$(dirname "$SYSTEM_CONF")"
    ln -s "$SLURM_CONF" "$SYSTEM_CONF"
}

start_munged() {
    pid_of munged >/dev/null && return 0
    if [[ ! -s $DIR/munge/munge.key ]]; then
        runuser -u munge -- mungekey --create --keyfile="$DIR/munge/munge.key"
    fi
    # munged refuses a log file that its own user does not own.
    [[ -e $DIR/munge/munged.log ]] \
        || install -o munge -g munge -m 0644 /dev/null "$DIR/munge/munged.log"
    runuser -u munge -- munged --key-file="$DIR/munge/munge.key" \
        --socket="$DIR/munge/munge.socket" --pid-file="$(pid_file munged)" \
        --log-file="$DIR/munge/munged.log" --seed-file="$DIR/munge/munged.seed" \
        </dev/null >>"$DIR/munge/munged.log" 2>&1 \
        || die 1 "munged did not start; see $DIR/munge/munged.log"
    wait_for 10 munged pid_of munged
}

sql() { mariadb --no-defaults --socket="$MYSQL_UNIX_PORT" -u root "$@"; }

start_mariadbd() {
    if ! pid_of mariadbd >/dev/null; then
        if [[ ! -d $DIR/mysql/data/mysql ]]; then
            mariadb-install-db --no-defaults --datadir="$DIR/mysql/data" --user=mysql \
                --auth-root-authentication-method=socket --skip-test-db \
                >"$DIR/log/mariadb-install.log" 2>&1 \
                || die 1 "mariadb-install-db failed; see $DIR/log/mariadb-install.log"
        fi
        # --no-defaults: a site's /etc/mysql/my.cnf must not move the socket or open TCP.
        setsid mariadbd --no-defaults --user=mysql --datadir="$DIR/mysql/data" \
            --socket="$MYSQL_UNIX_PORT" --pid-file="$(pid_file mariadbd)" \
            --skip-networking --log-error="$DIR/log/mariadbd.log" \
            </dev/null >>"$DIR/log/mariadbd.log" 2>&1 &
        wait_for 60 mariadbd sql -e "SELECT 1"
    fi
    # The slurm OS user logs in through the socket: no password to keep anywhere.
    sql -e "CREATE USER IF NOT EXISTS 'slurm'@'localhost' IDENTIFIED VIA unix_socket;
            GRANT ALL ON slurm_acct_db.* TO 'slurm'@'localhost';"
}

start_slurmdbd() {
    pid_of slurmdbd >/dev/null || slurmdbd </dev/null >>"$DIR/log/slurmdbd.log" 2>&1 \
        || die 1 "slurmdbd did not start; see $DIR/log/slurmdbd.log"
    wait_for 60 slurmdbd timeout 10 sacctmgr -n show cluster
    # slurmctld registers only with a cluster the database knows.
    if [[ -z $(sacctmgr -n -P show cluster "$CLUSTER" format=cluster) ]]; then
        sacctmgr -i add cluster "$CLUSTER" >/dev/null
    fi
    # An account, so that the profile's SITE account is filled in as on a real site
    # (the executor checks it with sacctmgr before it submits).
    local user
    user=$(id -un)
    if [[ -z $(sacctmgr -n -P show assoc cluster="$CLUSTER" account="$ACCOUNT" \
                user="$user" format=account) ]]; then
        sacctmgr -i add account "$ACCOUNT" cluster="$CLUSTER" >/dev/null
        sacctmgr -i add user "$user" account="$ACCOUNT" cluster="$CLUSTER" >/dev/null
    fi
}

start_slurmctld() {
    pid_of slurmctld >/dev/null || slurmctld </dev/null >>"$DIR/log/slurmctld.log" 2>&1 \
        || die 1 "slurmctld did not start; see $DIR/log/slurmctld.log"
    wait_for 60 slurmctld timeout 10 scontrol ping
}

node_state() { timeout 10 sinfo -h -n "$HOST" -o %T; }
node_idle() { [[ $(node_state) =~ ^(idle|mixed|allocated) ]]; }

start_slurmd() {
    # Jobs inherit slurmd's niceness, and slurmd started under nice 10 renices itself
    # to 19 unless -n names the value: -n keeps jobs at the caller's, like a local run.
    local niceness=()
    (( $(nice) == 0 )) || niceness=(-n "$(nice)")
    pid_of slurmd >/dev/null || slurmd -N "$HOST" "${niceness[@]}" </dev/null \
        >>"$DIR/log/slurmd.log" 2>&1 || die 1 "slurmd did not start; see $DIR/log/slurmd.log"
    # A node left down by an earlier crash: ReturnToService=2 covers most, not drain.
    if [[ $(node_state) =~ drain|down ]]; then
        scontrol update nodename="$HOST" state=resume 2>/dev/null || true
    fi
    wait_for 60 "node $HOST" node_idle
}

need_root() {
    (( EUID == 0 )) \
        || die 77 "needs root: it installs packages and starts daemons as munge, mysql, slurm"
    mkdir -p "$DIR/log"
}

install_only() {
    need_root
    install_packages
    log "install: ${PACKAGES[*]} present"
}

up() {
    need_root
    install_packages
    make_dirs
    write_configs
    # The order matters: each daemon needs the one before it.
    start_munged
    start_mariadbd
    start_slurmdbd
    start_slurmctld
    start_slurmd
    log "up: cluster $CLUSTER, node $HOST;" $(env_lines)
}

# stop NAME: TERM the daemon of NAME's pid file, KILL it after 20 s.
stop() {
    local pid
    pid=$(pid_of "$1") || { rm -f "$(pid_file "$1")"; return 0; }
    kill -TERM "$pid" 2>/dev/null || true
    for _ in $(seq 100); do
        [[ -d /proc/$pid ]] || break
        sleep 0.2
    done
    [[ -d /proc/$pid ]] && { log "$1 ($pid) ignored TERM; killing it"; kill -KILL "$pid"; }
    rm -f "$(pid_file "$1")"
}

# Our job steps: slurmstepd processes that inherited this cluster's SLURM_CONF.
our_stepds() {
    local pid
    for pid in $(pgrep -x slurmstepd); do
        tr '\0' '\n' <"/proc/$pid/environ" 2>/dev/null \
            | grep -qx "SLURM_CONF=$SLURM_CONF" && echo "$pid"
    done
    return 0
}

down() {
    # Jobs outlive slurmd (each step is its own slurmstepd): cancel them all while the
    # controller still runs, and wait until their steps are gone.
    if pid_of slurmctld >/dev/null; then
        timeout 10 squeue -h -o %i 2>/dev/null | xargs -r timeout 10 scancel 2>/dev/null || true
    fi
    local deadline=$(( SECONDS + 30 ))
    while [[ -n $(our_stepds) ]] && (( SECONDS < deadline )); do
        sleep 0.5
    done
    for name in slurmd slurmctld slurmdbd mariadbd munged; do
        stop "$name"
    done
    if [[ -L $SYSTEM_CONF && $(readlink "$SYSTEM_CONF") == "$SLURM_CONF" ]]; then
        rm -f "$SYSTEM_CONF"
    fi
    local left
    left=$(our_stepds)
    if [[ -n $left ]]; then
        kill -KILL $left 2>/dev/null || true
        die 1 "down: job steps outlived their cancel and were killed: $left"
    fi
    log "down: no daemon or job step of $DIR left"
}

status() {
    local all=0 pid
    for name in munged mariadbd slurmdbd slurmctld slurmd; do
        if pid=$(pid_of "$name"); then echo "$name running ($pid)"; else
            echo "$name stopped"; all=3; fi
    done
    (( all == 0 )) && node_idle && sinfo && return 0
    return 3
}

env_lines() {
    echo "SLURM_CONF=$SLURM_CONF"
    echo "LOOSEJAM_SLURM_ACCOUNT=$ACCOUNT"
    echo "LOOSEJAM_SLURM_PARTITION=$PARTITION"
}

case ${1:-} in
    install) install_only ;;
    up) up ;;
    down) down ;;
    status) status ;;
    env) env_lines ;;
    *) die 2 "usage: $0 install|up|down|status|env" ;;
esac
