"""A test script's run under a hard time limit: whatever fails, the limit included, is the
test's verdict (exit 1, after the run's own cleanup)."""
import signal


def run_with_hard_timeout(seconds, run, *args):
    def on_alarm(*_):
        raise RuntimeError("hard timeout of %d s" % seconds)

    signal.signal(signal.SIGALRM, on_alarm)
    signal.alarm(seconds)
    try:
        return run(*args)
    except Exception as e:  # noqa: BLE001 - any failure is the test's verdict, after cleanup
        print("FAIL:", e)
        return 1
