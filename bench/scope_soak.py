#!/usr/bin/env python3
"""The scope's page under an hour of rows, compressed: bench/scope_soak (built with the
project) serves `seconds` of a `rate` Hz stream at `pace` rows per wall second, and a
headless chromium page watches it. Prints, about every 10 s, the rows the page got, kept and
was told it skipped, and its JavaScript heap; then the server's own figures.

  bench/scope_soak.py build [seconds=3600] [rate=1000] [pace=20000]"""
import os
import shutil
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "host", "scope"))
import cdp  # noqa: E402


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else "build"
    seconds, rate, pace = (sys.argv[2:5] + ["3600", "1000", "20000"][len(sys.argv[2:5]):])
    browser = cdp.Chromium(shutil.which("chromium"))
    soak = subprocess.Popen([os.path.join(build, "bench", "scope_soak"), seconds, rate, pace],
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    try:
        url = soak.stdout.readline().split("scope: ", 1)[1].strip()
        print(soak.stdout.readline().strip(), flush=True)
        page = browser.open(url)
        while not page.eval("window.obsctlScope && obsctlScope.state().columns.length > 0"):
            time.sleep(0.2)
        lines = []
        reader = threading.Thread(target=lambda: lines.extend(soak.stdout), daemon=True)
        reader.start()
        soak.stdin.write("go\n")
        soak.stdin.flush()
        t0 = time.monotonic()
        print("wall_s  received  kept  skipped  js_heap_MB", flush=True)
        last = None
        ending = False
        while True:
            s = page.eval("obsctlScope.state()")
            heap = browser.send("Runtime.getHeapUsage", {}, page.session)["usedSize"] / 1e6
            skipped = s["counters"]["displaySkipped"] if s["counters"] else 0
            print("%6.0f  %8d  %6d  %7d  %8.1f" % (time.monotonic() - t0, s["received"], s["kept"], skipped, heap),
                  flush=True)
            if s["ended"]:
                break
            # Every row written and the page has caught up: end the stream.
            if any(l.startswith("pushed") for l in lines) and (s["received"], skipped) == last and not ending:
                soak.stdin.write("end\n")
                soak.stdin.flush()
                ending = True
            last = (s["received"], skipped)
            time.sleep(10)
        page.eval("new Promise(r => setTimeout(r, 2000))")
        browser.send("HeapProfiler.collectGarbage", {}, page.session)
        heap = browser.send("Runtime.getHeapUsage", {}, page.session)["usedSize"] / 1e6
        print("after garbage collection: js_heap_MB %.1f" % heap)
        soak.wait(timeout=30)
        reader.join(timeout=5)
        for line in lines:
            print(line.strip())
    finally:
        browser.close()
        soak.kill()
        soak.wait()


if __name__ == "__main__":
    main()
