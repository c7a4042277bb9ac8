"""The chat in a real pseudo-terminal, as a person uses it: mistakes, Ctrl-C, a bad folder."""

from __future__ import annotations

import os
import pty
import select
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _own_terminal() -> None:
    """Make the pseudo-terminal the child's controlling terminal, so Ctrl-C is SIGINT."""
    import fcntl
    import termios

    os.setsid()
    fcntl.ioctl(0, termios.TIOCSCTTY, 0)


class Terminal:
    """``nav-chat chat`` on a pseudo-terminal; ``expect`` reads until a text shows."""

    def __init__(self, args: list[str]) -> None:
        self.master, slave = pty.openpty()
        env = {**os.environ, "PYTHONPATH": str(ROOT), "TERM": "dumb", "COLUMNS": "200"}
        self.proc = subprocess.Popen(
            [sys.executable, "-c", "from navchat.cli import main; main()", *args],
            stdin=slave,
            stdout=slave,
            stderr=slave,
            env=env,
            close_fds=True,
            preexec_fn=_own_terminal,
        )
        os.close(slave)
        self.seen = ""

    def expect(self, text: str, timeout: float = 120.0) -> str:
        end = time.monotonic() + timeout
        while text not in self.seen:
            left = end - time.monotonic()
            if left <= 0 or (self.proc.poll() is not None and not self._ready(0)):
                msg = (
                    f"{text!r} never appeared (exit code {self.proc.poll()}); "
                    f"the screen so far:\n{self.seen[-2000:]}"
                )
                raise AssertionError(msg)
            if self._ready(min(left, 0.5)):
                try:
                    self.seen += os.read(self.master, 65536).decode("utf-8", "replace")
                except OSError:
                    break
        at = self.seen.index(text) + len(text)
        before, self.seen = self.seen[:at], self.seen[at:]
        return before

    def _ready(self, timeout: float) -> bool:
        return bool(select.select([self.master], [], [], timeout)[0])

    def send(self, text: str) -> None:
        os.write(self.master, text.encode())

    def close(self) -> int:
        try:
            return self.proc.wait(timeout=30)
        finally:
            os.close(self.master)


@pytest.fixture
def terminal(tmp_path: Path) -> Terminal:
    env_cache = os.environ.get("NAVCHAT_CACHE_DIR")
    assert env_cache, "the session fixture sets a private cache"
    # /proc cannot hold a folder, not even for root: pictures cannot be written there.
    term = Terminal(["chat", "--map", "liechtenstein", "--start", "47.06,9.52",
                     "--pictures", "/proc/nav-chat-pictures"])  # fmt: skip
    term.expect("Ready.")
    term.expect("you> ")
    return term


def test_the_chat_survives_mistakes_and_ctrl_c(terminal: Terminal) -> None:
    terminal.send("fly to Vaduz\n")
    answer = terminal.expect("you> ")
    assert "Plan (exact)" in answer
    assert "No picture: cannot write to /proc/nav-chat-pictures" in answer
    terminal.send("export gpx /no/such/dir/route.gpx\n")
    assert "Sorry: cannot write /no/such/dir/route.gpx" in terminal.expect("you> ")
    terminal.send("read " + "!" * 200 + "a\n")
    assert "Sorry: the formula nests too deeply" in terminal.expect("you> ")
    # The prompt is on screen once input() has written it; let it reach the read itself, as a
    # person's Ctrl-C would, before interrupting (a loaded machine may lag between the two).
    time.sleep(0.5)
    terminal.send("\x03")  # Ctrl-C at the prompt: a fresh line, the session goes on
    terminal.expect("(Ctrl-D or 'quit' to leave)")
    terminal.expect("you> ")
    terminal.send("why\n")
    assert "F(a)" in terminal.expect("you> ")  # the plan from before is still there
    terminal.send("quit\n")
    terminal.expect("Bye.")
    assert terminal.close() == 0
