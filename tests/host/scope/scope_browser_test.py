#!/usr/bin/env python3
"""The scope in a real browser (Debian's chromium, headless): `obsctl simavr --pty` runs the
firmware, `obsctl log --scope` logs it and serves the page, and the page is read through the
DevTools protocol. Nothing here waits for a wall-clock figure: every check is "the count
rose", "nothing moved", or "equal to the CSV", with generous deadlines only as a bound.

  scope_browser_test.py OBSCTL FIRMWARE.elf FIRMWARE.json OUTDIR [--screenshot DOCS.png]

Exit 0 pass, 1 fail, 77 skipped (no chromium: CTest's SKIP_RETURN_CODE)."""
import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cdp  # noqa: E402
import png_stats  # noqa: E402

SKIP = 77
HARD_TIMEOUT = 150     # the whole test, whatever happens
BLUE, RED = (31, 119, 180), (214, 39, 40)  # the page's first two line colours

failures = []


T0 = time.monotonic()


def check(ok, what):
    print("%5.1f s " % (time.monotonic() - T0) + ("ok:   " if ok else "FAIL: ") + what, flush=True)
    if not ok:
        failures.append(what)
    return ok


def start(args, **kw):
    # Its own process group, so cleanup ends it and anything it started.
    return subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True, **kw)


def read_prefixed(proc, prefix, lines, deadline=30):
    """The rest of the first output line starting with prefix (other lines kept in `lines`)."""
    end = time.monotonic() + deadline
    while time.monotonic() < end:
        line = proc.stdout.readline()
        if not line:
            break
        lines.append(line)
        if line.startswith(prefix):
            return line[len(prefix):].strip()
    raise RuntimeError("no '%s' line; output:\n%s" % (prefix, "".join(lines)))


def stop(proc):
    if proc and proc.poll() is None:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    if proc:
        proc.wait()


def wait_for(page, expression, what, deadline=30.0):
    """Polls a JS expression until truthy; returns its value."""
    end = time.monotonic() + deadline
    while True:
        try:
            value = page.eval(expression)
        except cdp.BrowserError:  # between documents, while a reload is under way
            value = None
        if value:
            return value
        if time.monotonic() > end:
            raise RuntimeError("timed out waiting for " + what)
        time.sleep(0.2)


def state(page):
    return page.eval("obsctlScope.state()")


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], [[float(v) for v in r] for r in rows[1:]]


def step_spacings(rows, col_step=1):
    return [b[col_step] - a[col_step] for a, b in zip(rows, rows[1:])]


def screenshot_ok(png, what):
    s = png_stats.stats(png, near=(BLUE, RED), tolerance=30)
    print("      %s: %dx%d, %.1f %% non-white, %d colours, %d blue and %d red of the sampled pixels" % (
        what, s["width"], s["height"], 100 * s["non_white"], s["colours"], s["near"][0], s["near"][1]))
    return check(s["non_white"] > 0.03 and s["colours"] > 20 and s["near"][0] >= 50 and s["near"][1] >= 50,
                 what + " is not blank: charts with both line colours drawn")


def compare_rows(page_rows, csv_rows, what):
    """Every page row equals the CSV's row of the same seq, value for value (bit-exact doubles)."""
    by_seq = {r[0]: r for r in csv_rows}
    bad = [r for r in page_rows if by_seq.get(r[0]) != r]
    if bad:
        print("      first differing page row:", bad[0], "CSV:", by_seq.get(bad[0][0]))
    return check(len(page_rows) > 0 and not bad, "%s: %d rows, every value equal to the CSV's" % (what, len(page_rows)))


def run(obsctl, elf, firmware, out, docs_png):
    chromium = shutil.which("chromium")
    if not chromium:
        print("SKIP: Debian's chromium is not installed (scripts/install-deps.sh installs it)")
        return SKIP
    os.makedirs(out, exist_ok=True)
    csv_path = os.path.join(out, "run.csv")
    sim = log = browser = None
    try:
        # The browser first: it is the slowest to start, and the session's clock runs from log's start.
        browser = cdp.Chromium(chromium)
        browser.open("about:blank")
        sim_lines, log_lines = [], []
        # No --seconds: the session lasts until the checks are done and SIGINT ends it.
        sim = start([obsctl, "simavr", elf, "--pty"])
        pty = read_prefixed(sim, "pty: ", sim_lines)
        log = start([obsctl, "log", "--port", pty, "--csv", csv_path,
                     "--firmware", firmware, "--send", "scenario=sweep", "--send", "start",
                     "--scope", "--scope-listen", "127.0.0.1:0"])
        url = read_prefixed(log, "scope: ", log_lines)
        page = browser.open(url)

        # Loads and streams: the layout, then rows.
        wait_for(page, "window.obsctlScope && obsctlScope.state().received > 20", "the first rows")
        s = state(page)
        check(s["live"] and s["connected"], "the page is live and connected")
        check(s["columns"][:4] == ["seq", "step", "t", "x1"], "the layout names the CSV's columns")
        check(len(s["charts"]) == 4 + 3 + 1, "charts: x1..x4 with estimates, error, u, y, RC outputs: %s" % s["charts"])

        # Rising, at one row per 10 firmware steps (the firmware's decimation): the count
        # grows by exactly the steps covered over 10, i.e. 100 rows per simulated second.
        latest = "(() => ({received: obsctlScope.state().received, last: obsctlScope.rows().slice(-1)[0]}))()"
        a = page.eval(latest)
        r1, first = a["received"], a["last"]
        wait_for(page, "obsctlScope.state().received > %d + 150" % r1, "150 more rows")
        b = page.eval(latest)
        r2, last = b["received"], b["last"]
        rows = page.eval("obsctlScope.rows()")
        check(r2 > r1, "the sample count rises (%d -> %d)" % (r1, r2))
        grown = r2 - r1
        steps = last[1] - first[1]
        check(grown == steps / 10, "rows gained (%d) = firmware steps covered (%d) / decimation 10" % (grown, steps))
        check(set(step_spacings(rows)) == {10.0}, "every row 10 steps after the previous one (no row lost)")

        # Pause: the display stops while rows keep arriving.
        page.eval("document.getElementById('pause').click()")
        p1 = state(page)
        drawn1 = page.eval("Chart.getChart(document.querySelector('canvas')).data.datasets[0].data.slice(-1)[0].x")
        wait_for(page, "obsctlScope.state().received > %d + 100" % p1["received"], "rows while paused")
        p2 = state(page)
        drawn2 = page.eval("Chart.getChart(document.querySelector('canvas')).data.datasets[0].data.slice(-1)[0].x")
        check(p2["paused"] and p2["draws"] == p1["draws"] and p2["shown"] == p1["shown"] and drawn1 == drawn2,
              "paused: no redraw and the same rows shown (last t %s) while %d rows arrived"
              % (drawn1, p2["received"] - p1["received"]))
        page.eval("document.getElementById('pause').click()")
        wait_for(page, "obsctlScope.state().shown.lastStep > %d" % p1["shown"]["lastStep"], "the display to move on")
        check(not state(page)["paused"], "resumed: the display moves on")

        # Time window, zoom (a real mouse drag across the first chart), fixed y scale.
        page.eval("document.getElementById('window').value = '1'; document.getElementById('window').dispatchEvent(new Event('change'))")
        w = state(page)["shown"]
        check(100 <= w["count"] <= 101 and w["lastStep"] - w["firstStep"] <= 1000,
              "a 1 s window shows 1 s of rows (%d rows, steps %s..%s)" % (w["count"], w["firstStep"], w["lastStep"]))
        box = page.eval("(r => [r.left, r.top, r.width, r.height])(document.querySelector('.plot').getBoundingClientRect())")
        y = box[1] + box[3] / 2
        x0, x1 = box[0] + box[2] * 0.45, box[0] + box[2] * 0.65
        for kind, x in (("mousePressed", x0), ("mouseMoved", (x0 + x1) / 2), ("mouseReleased", x1)):
            page.mouse(kind, x, y)
        z = page.eval("obsctlScope.state()")
        check(z["zoom"] is not None and 0 < z["shown"]["count"] < w["count"] and not page.eval("document.getElementById('zoom-reset').disabled"),
              "a drag zooms every chart to the dragged span (%s rows, t %s)" % (z["shown"]["count"], z["zoom"]))
        page.eval("document.getElementById('zoom-reset').click()")
        page.eval("document.getElementById('window').value = '10'; document.getElementById('window').dispatchEvent(new Event('change'))")
        check(page.eval("obsctlScope.state().zoom") is None, "reset zoom: back to the time window")
        page.eval("""(p => { const s = p.querySelector('select'); s.value = 'fixed'; s.dispatchEvent(new Event('change'));
                     const [lo, hi] = p.querySelectorAll('input'); lo.value = '-2'; hi.value = '3';
                     hi.dispatchEvent(new Event('change')); })(document.querySelector('.panel'))""")
        y_range = page.eval("(c => [c.scales.y.min, c.scales.y.max])(Chart.getChart(document.querySelector('canvas')))")
        check(y_range == [-2, 3], "a fixed y scale holds the given range: %s" % y_range)

        # Reload: the page comes back with every row the server kept (the whole session so
        # far: it keeps 65536), and streams on.
        before = state(page)["received"]
        page.eval("window.beforeReload = true; setTimeout(() => location.reload(), 0)")
        wait_for(page, "!window.beforeReload && window.obsctlScope && obsctlScope.state().received > %d" % before,
                 "the reloaded page's rows")
        rows = page.eval("obsctlScope.rows()")
        check(rows[0][1] == 0 and set(step_spacings(rows)) == {10.0},
              "reloaded: %d rows from step 0, none missing" % len(rows))

        # A closed tab: the session does not notice; a new tab gets the history and the stream.
        page.close()
        page = browser.open(url)
        wait_for(page, "window.obsctlScope && obsctlScope.state().received > %d" % len(rows), "the new tab's rows")
        check(page.eval("obsctlScope.rows()[0][1]") == 0, "a new tab after a closed one: rows from step 0 again")

        # Run-time switches from the page, with the firmware's reply shown.
        page.eval("document.getElementById('decimation').value = '5'; document.getElementById('set-decimation').click()")
        reply = wait_for(page, "(t => t.includes('->') && !t.endsWith('...') && t)(document.getElementById('reply').textContent)",
                         "the decimation reply")
        check(reply == "decimation=5 -> ACK", "the page's decimation=5 answered: %r" % reply)
        mark = state(page)["received"]
        wait_for(page, "obsctlScope.state().received > %d + 100" % mark, "rows at decimation 5")
        tail = page.eval("obsctlScope.rows().slice(-50)")
        check(set(step_spacings(tail)) == {5.0}, "rows now 5 steps apart")
        page.eval("document.getElementById('scenario').value = 'sine140'; document.getElementById('set-scenario').click()")
        reply = wait_for(page, "(t => t.startsWith('scenario') && !t.endsWith('...') && t)(document.getElementById('reply').textContent)",
                         "the scenario reply")
        check(reply == "scenario=sine140 -> ACK", "the page's scenario=sine140 answered: %r" % reply)
        page.eval("document.querySelector('[data-command=status]').click()")
        reply = wait_for(page, "(t => t.startsWith('status ->') && !t.endsWith('...') && t)(document.getElementById('reply').textContent)",
                         "the status reply")
        check("scenario 1 decimation 5" in reply, "STATUS shows the page's switches: %r" % reply)

        # RESET from the page: the loop starts again from x0 (a new run on the page's time axis).
        mark = state(page)["received"]
        page.eval("document.querySelector('[data-command=reset]').click()")
        reply = wait_for(page, "(t => t.startsWith('reset ->') && !t.endsWith('...') && t)(document.getElementById('reply').textContent)",
                         "the reset reply")
        check(reply == "reset -> ACK", "the page's reset answered: %r" % reply)
        # The ACK can come before the new run's first rows: wait for a second segment and
        # half a second of rows after the click, so that the display has the new run to show.
        wait_for(page, "obsctlScope.state().segments === 2 && obsctlScope.state().received > %d + 100" % mark,
                 "rows of the new run")
        check(state(page)["shown"]["firstStep"] == 0, "after the reset the page shows the new run from step 0")

        # Screenshot of the live page: the response from x0, xhat0 in the sine140 scenario.
        wait_for(page, "obsctlScope.state().draws > %d + 2" % state(page)["draws"], "a fresh drawing")
        page.eval("new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))")  # painted
        png = page.screenshot()
        with open(os.path.join(out, "scope.png"), "wb") as f:
            f.write(png)
        screenshot_ok(png, "live screenshot")
        if docs_png:
            shutil.copyfile(os.path.join(out, "scope.png"), docs_png)

        # STOP and START from the page: the rows stop, then come again.
        page.eval("document.querySelector('[data-command=stop]').click()")
        reply = wait_for(page, "(t => t.startsWith('stop ->') && !t.endsWith('...') && t)(document.getElementById('reply').textContent)",
                         "the stop reply")
        check(reply == "stop -> ACK", "the page's stop answered: %r" % reply)
        time.sleep(1.0)  # rows sent before the ACK reach the page through the stream's next poll
        stopped = state(page)["received"]
        time.sleep(1.0)
        check(state(page)["received"] == stopped, "stopped: no row arrives (%d)" % stopped)
        page.eval("document.querySelector('[data-command=start]').click()")
        reply = wait_for(page, "(t => t.startsWith('start ->') && !t.endsWith('...') && t)(document.getElementById('reply').textContent)",
                         "the start reply")
        check(reply == "start -> ACK", "the page's start answered: %r" % reply)
        wait_for(page, "obsctlScope.state().received > %d" % stopped, "rows after START")

        # The session ends (Ctrl-C): the page is told, keeps its rows, and they are the CSV's.
        log.send_signal(signal.SIGINT)
        code = log.wait(timeout=30)
        log_lines += log.stdout.readlines()
        check(code == 0, "obsctl log exits 0 (%s)" % "".join(log_lines[-1:]).strip())
        wait_for(page, "obsctlScope.state().ended", "the end of the session")
        header_row, csv_rows = read_csv(csv_path)
        page_rows = page.eval("obsctlScope.rows()")
        check(header_row == state(page)["columns"], "the page's columns are the CSV's")
        check(len(page_rows) == len(csv_rows), "the page got every logged row (%d page, %d CSV)" % (len(page_rows), len(csv_rows)))
        compare_rows(page_rows, csv_rows, "live page")
        shown = page.eval("obsctlScope.shownCsv()").splitlines()
        shown_rows = [[float(v) for v in line.split(",")] for line in shown[1:]]
        check(shown[0].split(",") == header_row and len(shown_rows) > 100, "the CSV download has the shown rows")
        compare_rows(shown_rows, csv_rows, "downloaded CSV")

        # Offline: the same run from obsctl plot, twice the same bytes, the same rows drawn.
        html = os.path.join(out, "run.html")
        html2 = os.path.join(out, "run_again.html")
        for target in (html, html2):
            p = subprocess.run([obsctl, "plot", csv_path, "-o", target, "--firmware", firmware],
                               capture_output=True, text=True, timeout=60)
            check(p.returncode == 0, "obsctl plot exits 0: %s%s" % (p.stdout.strip(), p.stderr.strip()))
        with open(html, "rb") as a, open(html2, "rb") as b:
            check(a.read() == b.read(), "obsctl plot is deterministic (same bytes twice)")
        offline = browser.open("file://" + os.path.abspath(html))
        wait_for(offline, "window.obsctlScope && obsctlScope.state().draws > 0", "the offline page to draw")
        o = state(offline)
        check(not o["live"] and o["charts"] == state(page)["charts"], "offline: the same views as the live page")
        resets = [i for i in range(1, len(csv_rows)) if csv_rows[i][1] <= csv_rows[i - 1][1]]
        latest = len(csv_rows) - (resets[-1] if resets else 0)
        check(o["segments"] == len(resets) + 1 and o["shown"]["count"] == latest,
              "offline: %d runs (RESETs), every row of the latest shown (%d)" % (o["segments"], o["shown"]["count"]))
        compare_rows(offline.eval("obsctlScope.rows()"), csv_rows, "offline page")
        png = offline.screenshot()
        with open(os.path.join(out, "run.png"), "wb") as f:
            f.write(png)
        screenshot_ok(png, "offline screenshot")
    finally:
        if browser:
            browser.close()
        stop(log)
        stop(sim)
    print("%d failure(s)" % len(failures))
    return 1 if failures else 0


def main():
    args = sys.argv[1:]
    docs_png = None
    if "--screenshot" in args:
        i = args.index("--screenshot")
        docs_png = args[i + 1]
        del args[i:i + 2]
    if len(args) != 4:
        print(__doc__)
        return 2

    def on_alarm(*_):
        raise RuntimeError("hard timeout of %d s" % HARD_TIMEOUT)

    signal.signal(signal.SIGALRM, on_alarm)
    signal.alarm(HARD_TIMEOUT)
    try:
        return run(*args, docs_png)
    except Exception as e:  # noqa: BLE001 - any failure is the test's verdict, after cleanup
        print("FAIL:", e)
        return 1


if __name__ == "__main__":
    sys.exit(main())
