#!/usr/bin/env python3
"""obsctl hil --scope, read as a page reads it (Server-Sent Events, no browser): the HIL
firmware on `obsctl simavr --pty`, the plant on the host; every row the stream carries
equals the run's CSV, the counters come, the stream ends with the run, and the page's
commands are refused (the HIL firmware takes none mid-run).

  scope_hil_test.py OBSCTL HIL.elf HIL_SPEC.toml GAINS.json OUTDIR"""
import csv
import json
import os
import signal
import subprocess
import sys
import urllib.error
import urllib.request

from hard_timeout import run_with_hard_timeout

HARD_TIMEOUT = 120
failures = []


def check(ok, what):
    print(("ok:   " if ok else "FAIL: ") + what, flush=True)
    if not ok:
        failures.append(what)


def events(url):
    """(event, data) pairs of a Server-Sent Events stream until it ends."""
    with urllib.request.urlopen(url, timeout=30) as stream:
        kind, data = None, []
        for raw in stream:
            line = raw.decode().rstrip("\n")
            if line == "":
                if kind:
                    yield kind, "\n".join(data)
                kind, data = None, []
            elif line.startswith("event: "):
                kind = line[7:]
            elif line.startswith("data: "):
                data.append(line[6:])


def read_prefixed(proc, prefix):
    """The rest of the first output line starting with prefix; the output so far if none."""
    lines = []
    for line in proc.stdout:
        lines.append(line)
        if line.startswith(prefix):
            return line[len(prefix):].strip()
    raise RuntimeError("no '%s' line; output:\n%s" % (prefix, "".join(lines)))


def run(obsctl, elf, spec, gains, out):
    os.makedirs(out, exist_ok=True)
    csv_path = os.path.join(out, "hil.csv")
    sim = hil = None
    try:
        sim = subprocess.Popen([obsctl, "simavr", elf, "--pty"], stdout=subprocess.PIPE, text=True,
                               start_new_session=True)
        pty = read_prefixed(sim, "pty: ")
        hil = subprocess.Popen([obsctl, "hil", spec, "--gains", gains, "--port", pty, "--seconds", "3", "--csv", csv_path,
                                "--allow-missed", "--scope", "--scope-listen", "127.0.0.1:0"],
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True)
        url = read_prefixed(hil, "scope: ")
        layout, rows, counters, ended = None, [], [], False
        refused = None
        for kind, data in events(url + "events"):
            if kind == "layout":
                layout = json.loads(data)
            elif kind == "rows":
                rows += json.loads(data)["rows"]
                if refused is None:
                    req = urllib.request.Request(url + "command", data=b"stop", method="POST",
                                                 headers={"X-Obsctl-Scope": "1"})
                    try:
                        urllib.request.urlopen(req, timeout=10)
                        refused = False
                    except urllib.error.HTTPError as e:
                        refused = e.code == 409 and "takes no commands" in json.loads(e.read())["reply"]
            elif kind == "counters":
                counters.append(json.loads(data))
            elif kind == "end":
                ended = True
        out_text = hil.communicate(timeout=60)[0]
        check(hil.returncode == 0, "obsctl hil exits 0")
        check(layout is not None and layout["live"] and not layout["commands"],
              "the layout says live, with no commands")
        check(refused is True, "a page's command is refused (409): the HIL firmware takes none mid-run")
        check(ended, "the stream ends with the run")
        with open(csv_path, newline="") as f:
            table = list(csv.reader(f))
        csv_rows = [[float(v) for v in r] for r in table[1:]]
        check(layout is not None and table[0] == layout["columns"], "the stream's columns are the CSV's")
        check(rows == csv_rows, "every row of the run streamed, equal to the CSV's (%d rows, %d in the CSV)"
              % (len(rows), len(csv_rows)))
        check(len(counters) > 0 and counters[-1]["samples"] == len(csv_rows),
              "the last counters count every row (%s)" % (counters[-1] if counters else None))
        print(out_text.strip().splitlines()[-1] if out_text.strip() else "")
    finally:
        for p in (hil, sim):
            if p and p.poll() is None:
                os.killpg(p.pid, signal.SIGKILL)
            if p:
                p.wait()
    return 1 if failures else 0


def main():
    if len(sys.argv) != 6:
        print(__doc__)
        return 2
    return run_with_hard_timeout(HARD_TIMEOUT, run, *sys.argv[1:])


if __name__ == "__main__":
    sys.exit(main())
