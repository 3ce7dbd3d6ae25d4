#!/usr/bin/python3
"""LinuxCNC's DISPLAY for ci/linuxcnc: runs one G-code program headless and records it.

LinuxCNC starts this as its user interface (`-ini INI`); when it exits, LinuxCNC shuts down.
It resets the estop, turns the machine on, homes it in place, opens the program named by
NURBS_LCNC_PROGRAM, starts `halsampler -t` (the realtime sampler of sim-xyz.hal) writing to
NURBS_LCNC_STREAM, runs the program until the interpreter is idle and the motion queue empty,
then stops the sampler. Any LinuxCNC error, or a run over NURBS_LCNC_TIMEOUT seconds, is one
line on stderr and exit 1.
"""

import os
import signal
import subprocess
import sys
import time

import linuxcnc

POLL_S = 0.01  # how often the state is polled; the sampler, not this loop, times the samples
REST_S = 0.25  # samples at rest recorded before the run starts and after it ends


def fail(message):
    print(f"run_program.py: {message}", file=sys.stderr)
    sys.exit(1)


def check_errors(errors):
    """Fails on any error LinuxCNC reports (a G-code the interpreter refuses, a limit, ...)."""
    error = errors.poll()
    if error and error[0] in (linuxcnc.NML_ERROR, linuxcnc.OPERATOR_ERROR):
        fail(f"LinuxCNC: {error[1]}")


def wait_for(stat, errors, condition, timeout_s, what):
    deadline = time.monotonic() + timeout_s
    while True:
        stat.poll()
        check_errors(errors)
        if condition(stat):
            return
        if time.monotonic() > deadline:
            fail(f"timed out after {timeout_s:g} s waiting for {what}")
        time.sleep(POLL_S)


def main():
    program = os.environ["NURBS_LCNC_PROGRAM"]
    stream = os.environ["NURBS_LCNC_STREAM"]
    timeout_s = float(os.environ.get("NURBS_LCNC_TIMEOUT", "600"))
    stat, command, errors = linuxcnc.stat(), linuxcnc.command(), linuxcnc.error_channel()

    wait_for(stat, errors, lambda s: s.task_state == linuxcnc.STATE_ESTOP, 30, "LinuxCNC to start")
    command.state(linuxcnc.STATE_ESTOP_RESET)
    command.state(linuxcnc.STATE_ON)
    wait_for(stat, errors, lambda s: s.task_state == linuxcnc.STATE_ON, 10, "machine on")
    command.mode(linuxcnc.MODE_MANUAL)
    command.home(-1)
    wait_for(stat, errors, lambda s: all(s.homed[:3]), 10, "homing")
    command.mode(linuxcnc.MODE_AUTO)
    wait_for(stat, errors, lambda s: s.task_mode == linuxcnc.MODE_AUTO, 10, "auto mode")
    command.program_open(program)
    command.wait_complete()
    check_errors(errors)

    with open(stream, "w", encoding="ascii") as out:
        sampler = subprocess.Popen(["halsampler", "-t"], stdout=out)
        try:
            time.sleep(REST_S)
            command.auto(linuxcnc.AUTO_RUN, 0)
            wait_for(stat, errors, lambda s: s.interp_state != linuxcnc.INTERP_IDLE, 10, "the program to start")
            wait_for(stat, errors,
                     lambda s: s.interp_state == linuxcnc.INTERP_IDLE and s.queue == 0 and
                     s.exec_state == linuxcnc.EXEC_DONE, timeout_s, "the program to end")
            time.sleep(REST_S)
        finally:
            sampler.send_signal(signal.SIGINT)
            try:
                sampler.wait(timeout=10)
            except subprocess.TimeoutExpired:
                sampler.kill()
                fail("halsampler did not stop")
    command.state(linuxcnc.STATE_OFF)


if __name__ == "__main__":
    main()
