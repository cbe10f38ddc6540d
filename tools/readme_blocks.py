"""Run the README's code blocks against the installed package; exit 1 if one fails.

    python tools/readme_blocks.py [README.md] [--extras plot,mesh] [--timeout 600]

Which blocks run: every fenced block whose info string is ``python`` or ``bash``
(other fences are documentation and are not counted). Each block runs in its own
fresh temporary working directory, so files it writes (``path="fixture.png"``)
land there and vanish; a block that mentions ``examples/`` finds a copy of the
repository's ``examples/`` in that directory.

- ``python`` blocks: the block's text on the stdin of ``PYTHON -`` (``__name__``
  is ``"__main__"``), PYTHON being ``--python`` (default: the interpreter running
  this script), with PYTHONPATH removed and MPLBACKEND=Agg, so that ``closure`` is
  the *installed* package, not this checkout.
- ``bash`` blocks: the block as one script, ``bash -e -o pipefail -c``, with the
  directory of PYTHON first on PATH (the ``closure`` console script). The commands
  run in an environment where the package is already installed, so a line
  ``python -m pip install ... && COMMAND`` runs as ``COMMAND`` (the quick start's
  ``pip install -e . && closure demo`` runs ``closure demo``). A line that only
  installs packages fails the block: annotate such a block ``ci: skip``.

Annotations: one-line HTML comments (invisible on GitHub and PyPI) on the lines
right before the opening fence, blank lines allowed in between, several allowed:

    <!-- needs: plot -->             the block needs these extras of pyproject.toml
    <!-- needs: plot, mesh -->       (comma-separated): it runs only if --extras
                                     names every one of them, else it is skipped
    <!-- ci: skip — reason -->       never run by this script, reason printed
                                     ("—", "-" or ":" before the reason)

Other HTML comments are ignored; a ``needs:``/``ci:`` comment that does not parse
is an error (exit 2), so that a typo cannot silently skip or run a block.

Output: one line per block (README line of its opening fence, language, ran /
skipped and why / FAILED, seconds), then a summary line. A failed block's stderr
(and its stdout, if any) follows its line. Exit status: 0 if every block ran or
was skipped, 1 if one failed, 2 on a malformed README or annotation.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
LANGUAGES = ("python", "bash")

_FENCE = re.compile(r"^ {0,3}(?P<fence>`{3,}|~{3,})\s*(?P<info>[^`\s]*)[^`]*$")
_COMMENT = re.compile(r"^\s*<!--(?P<body>.*?)-->\s*$")
_ANNOTATION = re.compile(r"^\s*(?P<key>needs|ci)\s*:(?P<value>.*)$", re.S)
_SKIP = re.compile(r"^\s*skip\s*(?:(?:—|–|-|:)\s*(?P<reason>.*\S))?\s*$", re.S)
_EXTRA = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]*$")
_PIP = r"(?:python3?\s+-m\s+)?pip3?\s+install\b"
_PIP_AND = re.compile(rf"^(?P<indent>\s*){_PIP}[^&#]*&&\s*(?P<rest>.*)$")
_PIP_ONLY = re.compile(rf"^\s*{_PIP}")


class ReadmeError(ValueError):
    """A malformed README: an unclosed fence or an annotation that does not parse."""


@dataclasses.dataclass
class Block:
    """One fenced block: its language, text, and the annotations before it."""

    line: int                  # 1-based line of the opening fence
    language: str              # "python" or "bash"
    text: str
    needs: tuple[str, ...] = ()
    skip: str | None = None    # the reason of a `ci: skip`, "" if none given


@dataclasses.dataclass
class Outcome:
    block: Block
    status: str                # "ran", "skipped" or "FAILED"
    why: str = ""
    seconds: float = 0.0
    stdout: str = ""
    stderr: str = ""


def _annotations(lines, fence_index):
    """The needs and the skip reason of the comments right before lines[fence_index]."""
    needs, skip = [], None
    i = fence_index - 1
    while i >= 0:
        line = lines[i]
        if not line.strip():
            i -= 1
            continue
        m = _COMMENT.match(line)
        if m is None:
            break
        a = _ANNOTATION.match(m.group("body"))
        if a is not None:
            key, value = a.group("key"), a.group("value")
            if key == "needs":
                names = [n.strip() for n in value.split(",")]
                if not names or not all(_EXTRA.match(n) for n in names):
                    raise ReadmeError(f"line {i + 1}: `needs:` takes extras separated by "
                                      f"commas, got {value.strip()!r}")
                needs.extend(names)
            else:
                s = _SKIP.match(value)
                if s is None:
                    raise ReadmeError(f"line {i + 1}: the only `ci:` annotation is "
                                      f"`ci: skip — reason`, got {value.strip()!r}")
                skip = s.group("reason") or ""
        i -= 1
    return tuple(dict.fromkeys(needs)), skip


def parse(markdown):
    """The python and bash blocks of a markdown text, in order, with their annotations."""
    lines = markdown.splitlines()
    blocks, i = [], 0
    while i < len(lines):
        m = _FENCE.match(lines[i])
        if m is None:
            i += 1
            continue
        fence, info, start = m.group("fence"), m.group("info").lower(), i
        close = re.compile(rf"^ {{0,3}}{re.escape(fence[0])}{{{len(fence)},}}\s*$")
        j = i + 1
        while j < len(lines) and not close.match(lines[j]):
            j += 1
        if j == len(lines):
            raise ReadmeError(f"line {start + 1}: the fence {fence} is never closed")
        if info in LANGUAGES:
            needs, skip = _annotations(lines, start)
            text = "\n".join(lines[start + 1:j]) + "\n"
            blocks.append(Block(start + 1, info, text, needs, skip))
        i = j + 1
    return blocks


def bash_script(text):
    """The bash block as run: `pip install ... && CMD` lines as CMD; None if a line only installs.

    Returns (script, note), note saying what was rewritten.
    """
    out, rewritten = [], []
    for line in text.splitlines():
        m = _PIP_AND.match(line)
        if m is not None:
            out.append(m.group("indent") + m.group("rest"))
            rewritten.append(m.group("rest").split("#")[0].strip())
        elif _PIP_ONLY.match(line):
            return None, f"installs packages ({line.strip()!r}): annotate it `ci: skip`"
        else:
            out.append(line)
    note = f"as: {'; '.join(rewritten)}" if rewritten else ""
    return "\n".join(out) + "\n", note


def _environment(python):
    env = dict(os.environ)
    env.pop("PYTHONPATH", None)
    env["MPLBACKEND"] = "Agg"
    # the venv's bin/ (not resolved: a venv's python is a symlink out of it)
    where = Path(shutil.which(python) or python).absolute().parent
    env["PATH"] = os.pathsep.join([str(where), env.get("PATH", "")])
    return env


def run_block(block, python=sys.executable, extras=(), timeout=600.0, root=ROOT):
    """Run one block (or skip it) in a fresh temporary directory; its Outcome."""
    if block.skip is not None:
        return Outcome(block, "skipped", "ci: skip" + (f" — {block.skip}" if block.skip else ""))
    missing = [n for n in block.needs if n not in extras]
    if missing:
        return Outcome(block, "skipped", f"needs: {', '.join(missing)}")
    if block.language == "python":
        argv, stdin, note = [python, "-"], block.text, ""
    else:
        script, note = bash_script(block.text)
        if script is None:
            return Outcome(block, "FAILED", note)
        argv, stdin = ["bash", "-e", "-o", "pipefail", "-c", script], None
    with tempfile.TemporaryDirectory(prefix="readme-block-") as tmp:
        examples = Path(root) / "examples"
        if "examples/" in block.text and examples.is_dir():
            shutil.copytree(examples, Path(tmp) / "examples")
        t0 = time.perf_counter()
        try:
            proc = subprocess.run(argv, input=stdin, stdin=None if stdin else subprocess.DEVNULL,
                                  cwd=tmp, env=_environment(python), capture_output=True,
                                  text=True, timeout=timeout)
        except subprocess.TimeoutExpired as exc:
            return Outcome(block, "FAILED", f"timed out after {timeout:g} s",
                           time.perf_counter() - t0, _text(exc.stdout), _text(exc.stderr))
        seconds = time.perf_counter() - t0
    if proc.returncode != 0:
        why = f"exit status {proc.returncode}" + (f", {note}" if note else "")
        return Outcome(block, "FAILED", why, seconds, proc.stdout, proc.stderr)
    return Outcome(block, "ran", note, seconds, proc.stdout, proc.stderr)


def _text(data):
    if data is None:
        return ""
    return data.decode(errors="replace") if isinstance(data, bytes) else data


def report(outcome, name, stream=None):
    stream = sys.stdout if stream is None else stream
    b = outcome.block
    why = f" ({outcome.why})" if outcome.why else ""
    seconds = f" {outcome.seconds:6.2f} s" if outcome.status != "skipped" else ""
    print(f"{name}:{b.line:<4} {b.language:<6} {outcome.status}{why}{seconds}", file=stream,
          flush=True)
    if outcome.status == "FAILED":
        for label, text in (("stderr", outcome.stderr), ("stdout", outcome.stdout)):
            if text.strip():
                print(f"  --- {label} of the block at line {b.line} ---", file=stream)
                print("\n".join("  " + t for t in text.rstrip().splitlines()), file=stream,
                      flush=True)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("readme", nargs="?", default=str(ROOT / "README.md"))
    ap.add_argument("--extras", default="",
                    help="comma-separated extras installed here: also run blocks that need them")
    ap.add_argument("--python", default=sys.executable,
                    help="interpreter of the install under test (default: this one)")
    ap.add_argument("--timeout", type=float, default=600.0, help="seconds per block")
    args = ap.parse_args(argv)
    extras = tuple(e.strip() for e in args.extras.split(",") if e.strip())
    path = Path(args.readme)
    try:
        blocks = parse(path.read_text(encoding="utf-8"))
    except ReadmeError as exc:
        print(f"{path.name}: {exc}", file=sys.stderr)
        return 2
    outcomes = []
    for block in blocks:
        outcome = run_block(block, python=args.python, extras=extras, timeout=args.timeout,
                            root=path.resolve().parent)
        report(outcome, path.name)
        outcomes.append(outcome)
    counts = {s: sum(o.status == s for o in outcomes) for s in ("ran", "skipped", "FAILED")}
    failed = [str(o.block.line) for o in outcomes if o.status == "FAILED"]
    print(f"{path.name}: {counts['ran']} ran, {counts['skipped']} skipped, "
          f"{counts['FAILED']} failed" + (f" (lines {', '.join(failed)})" if failed else ""),
          flush=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
