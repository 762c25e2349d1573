#!/usr/bin/env python3
"""What the live scope costs obsctl log: `seconds` of the firmware on `obsctl simavr --pty`
(at the decimation given, 1 kHz firmware), logged once without --scope and once with it and a
headless chromium page watching; prints each run's log summary line and its CPU time
(user + sys, from /proc of the child) and the page's row count.

  bench/scope_cpu.py build [seconds=20] [decimation=10]"""
import os
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "host", "scope"))
import cdp  # noqa: E402


def cpu_seconds(pid):
    with open("/proc/%d/stat" % pid) as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")  # utime + stime


def session(build, seconds, decimation, scope, browser):
    obsctl = os.path.join(build, "obsctl")
    sim = subprocess.Popen([obsctl, "simavr", os.path.join(build, "firmware", "obsctl_fw.elf"), "--pty"],
                           stdout=subprocess.PIPE, text=True, start_new_session=True)
    try:
        pty = sim.stdout.readline().split("pty: ", 1)[1].strip()
        args = [obsctl, "log", "--port", pty, "--firmware", os.path.join(build, "firmware", "gen", "firmware.json"),
                "--seconds", str(seconds), "--send", "decimation=%d" % decimation, "--send", "start"]
        if scope:
            args += ["--scope", "--scope-listen", "127.0.0.1:0"]
        log = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        page = None
        if scope:
            url = log.stdout.readline().split("scope: ", 1)[1].strip()
            page = browser.open(url)
        # Sample the CPU time just before it exits: poll until the summary arrives.
        cpu = 0.0
        out = []
        while log.poll() is None:
            try:
                cpu = cpu_seconds(log.pid)
            except (FileNotFoundError, ProcessLookupError):
                break
            time.sleep(0.2)
        out = log.stdout.read().strip().splitlines()
        rows = page.eval("obsctlScope.state().received") if page else None
        if page:
            page.close()
        return out[-1] if out else "", cpu, rows
    finally:
        os.killpg(sim.pid, signal.SIGINT)
        sim.wait()


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else "build"
    seconds = float(sys.argv[2]) if len(sys.argv) > 2 else 20.0
    decimation = int(sys.argv[3]) if len(sys.argv) > 3 else 10
    browser = cdp.Chromium(shutil.which("chromium"))
    try:
        for scope in (False, True):
            summary, cpu, rows = session(build, seconds, decimation, scope, browser)
            print("%-22s cpu %.2f s of %.0f s  %s%s" % ("log --scope + page:" if scope else "log:", cpu, seconds,
                                                      summary, "  page rows %d" % rows if scope else ""), flush=True)
    finally:
        browser.close()


if __name__ == "__main__":
    main()
