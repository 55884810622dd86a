"""Progress bars for campaigns and reproductions (tqdm, optional; Debian's python3-tqdm).

The C++ runs without the GIL in a worker thread; the caller's thread polls the engine's counters
(runs written, total, campaigns started) a few times a second and moves the bar. In a Jupyter
kernel the bar is tqdm's notebook widget when ipywidgets is importable, tqdm's text bar otherwise;
in a terminal it is tqdm's text bar on stderr.
"""

import sys


def _in_jupyter():
    shell = sys.modules.get("IPython")
    if shell is None:
        return False
    try:
        ip = shell.get_ipython()
    except AttributeError:
        return False
    return ip is not None and type(ip).__name__ == "ZMQInteractiveShell"


def wanted(progress):
    """None (the default): a bar when stderr is a terminal; True: always; False: never."""
    if progress is None:
        try:
            return sys.stderr.isatty()
        except (AttributeError, ValueError):
            return False
    return bool(progress)


def tqdm_class():
    """tqdm's notebook bar in Jupyter (if ipywidgets is there), its text bar otherwise; None
    without tqdm."""
    try:
        import tqdm as _tqdm  # noqa: F401
    except ImportError:
        return None
    if _in_jupyter():
        try:
            import ipywidgets  # noqa: F401
            from tqdm.notebook import tqdm
            return tqdm
        except ImportError:
            pass
    from tqdm import tqdm
    return tqdm


class CampaignBar:
    """A bar following a core.StopFlag's counters; one bar per campaign (a reproduction runs
    several: the bar is reset, with its stage in the description, when the next one starts)."""

    def __init__(self, tqdm, flag, desc):
        self._tqdm = tqdm
        self._flag = flag
        self._desc = desc
        self._bar = None
        self._stage = 0

    def update(self):
        stage, done, total = self._flag.progress()
        if stage == 0:
            return
        if stage != self._stage:
            if self._bar is not None:
                self._bar.close()
            desc = self._desc if stage == 1 else f"{self._desc} [{stage}]"
            self._bar = self._tqdm(total=total, initial=done, desc=desc, unit="run")
            self._stage = stage
        if done > self._bar.n:
            self._bar.update(done - self._bar.n)

    def close(self):
        if self._bar is not None:
            self.update()
            self._bar.close()


def run_polled(work, flag, progress, desc):
    """Run `work()` (C++ without the GIL) in a worker thread, moving a progress bar from `flag`'s
    counters when asked; Ctrl-C sets `flag` (the engine stops as on SIGINT) and is re-raised.
    Returns work()'s value or raises its exception."""
    import threading

    box = {}

    def target():
        try:
            box["value"] = work()
        except BaseException as e:  # noqa: BLE001 (re-raised in the caller's thread)
            box["error"] = e

    tqdm = tqdm_class() if progress else None
    bar = CampaignBar(tqdm, flag, desc) if tqdm is not None else None
    worker = threading.Thread(target=target, name="vtolkit-" + desc, daemon=True)
    worker.start()
    try:
        while worker.is_alive():
            worker.join(0.2)
            if bar is not None:
                bar.update()
    except KeyboardInterrupt:
        flag.set()
        worker.join()
        raise
    finally:
        if bar is not None:
            bar.close()
    if "error" in box:
        raise box["error"]
    return box["value"]
