"""tools/readme_blocks.py: the fence and annotation parser, the bash rewriting, and the runner."""

import importlib.util
import sys
import textwrap
from pathlib import Path

import pytest

_PATH = Path(__file__).resolve().parents[1] / "tools" / "readme_blocks.py"
_spec = importlib.util.spec_from_file_location("readme_blocks", _PATH)
rb = importlib.util.module_from_spec(_spec)
sys.modules["readme_blocks"] = rb   # dataclasses look the module up by name
_spec.loader.exec_module(rb)


def md(text):
    return textwrap.dedent(text).lstrip("\n")


def test_parse_keeps_python_and_bash_blocks_with_their_fence_lines_and_text():
    blocks = rb.parse(md("""
        # title

        ```python
        x = 1
        print(x)
        ```

        ```text
        not code
        ```

        ```bash
        closure demo
        ```

        ```
        no language
        ```
        """))
    assert [(b.line, b.language) for b in blocks] == [(3, "python"), (12, "bash")]
    assert blocks[0].text == "x = 1\nprint(x)\n"
    assert blocks[1].text == "closure demo\n"
    assert all(b.needs == () and b.skip is None for b in blocks)


def test_parse_tilde_and_longer_fences_contain_shorter_ones():
    blocks = rb.parse(md("""
        ~~~python
        s = '''
        ```
        '''
        ~~~
        ````bash
        echo a
        ```
        echo b
        ````
        """))
    assert [(b.line, b.language) for b in blocks] == [(1, "python"), (6, "bash")]
    assert "```" in blocks[0].text
    assert blocks[1].text == "echo a\n```\necho b\n"


def test_annotations_before_the_fence_blank_lines_allowed_several_combined():
    blocks = rb.parse(md("""
        <!-- needs: plot -->
        ```python
        import closure.plot
        ```

        <!-- needs: plot, mesh -->

        <!-- ci: skip — too slow -->
        <!-- an ordinary comment -->

        ```bash
        python -m benchmarks run
        ```
        """))
    assert blocks[0].needs == ("plot",) and blocks[0].skip is None
    assert blocks[1].needs == ("plot", "mesh")
    assert blocks[1].skip == "too slow"


@pytest.mark.parametrize("comment, reason", [
    ("<!-- ci: skip — the test command -->", "the test command"),
    ("<!-- ci: skip - pip installs -->", "pip installs"),
    ("<!-- ci: skip: long -->", "long"),
    ("<!--ci:skip-->", ""),
])
def test_skip_reasons(comment, reason):
    (block,) = rb.parse(f"{comment}\n```bash\nclosure demo\n```\n")
    assert block.skip == reason


def test_an_annotation_applies_only_to_the_block_right_after_it():
    blocks = rb.parse(md("""
        <!-- needs: plot -->
        Some text between the comment and the fence.

        ```python
        pass
        ```

        ```python
        pass
        ```
        """))
    assert [b.needs for b in blocks] == [(), ()]


@pytest.mark.parametrize("text, message", [
    ("<!-- ci: skp -->\n```python\npass\n```\n", "ci:"),
    ("<!-- needs: -->\n```python\npass\n```\n", "needs:"),
    ("<!-- needs: plot mesh -->\n```python\npass\n```\n", "needs:"),
    ("text\n```python\npass\n", "never closed"),
])
def test_malformed_annotations_and_unclosed_fences_are_errors(text, message):
    with pytest.raises(rb.ReadmeError, match=message):
        rb.parse(text)


def test_bash_script_runs_the_part_after_a_pip_install():
    script, note = rb.bash_script("python -m pip install -e . && closure demo\nls\n")
    assert script == "closure demo\nls\n"
    assert note == "as: closure demo"
    assert rb.bash_script("echo hi\n") == ("echo hi\n", "")


def test_bash_script_refuses_a_bare_pip_install():
    script, note = rb.bash_script('python -m pip install -e ".[test]"   # the solvers\necho\n')
    assert script is None
    assert "ci: skip" in note


def block(text, language="python", **kw):
    return rb.Block(line=1, language=language, text=text, **kw)


def test_run_block_skips_without_running():
    boom = "raise SystemExit(3)\n"
    out = rb.run_block(block(boom, skip="slow"))
    assert (out.status, out.why) == ("skipped", "ci: skip — slow")
    out = rb.run_block(block(boom, needs=("plot", "mesh")), extras=("plot",))
    assert (out.status, out.why) == ("skipped", "needs: mesh")
    out = rb.run_block(block(boom, needs=("plot",)), extras=("plot",))
    assert out.status == "FAILED" and "exit status 3" in out.why


def test_run_block_in_a_fresh_directory_each_time_without_pythonpath(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("PYTHONPATH", str(tmp_path))
    write = "import os\nassert 'PYTHONPATH' not in os.environ\nopen('fixture.png', 'w').close()\n"
    assert rb.run_block(block(write)).status == "ran"
    assert not (tmp_path / "fixture.png").exists()
    check = "import os\nassert not os.path.exists('fixture.png'), os.listdir()\n"
    assert rb.run_block(block(check)).status == "ran"


def test_run_block_bash_finds_the_examples_and_this_python(tmp_path):
    (tmp_path / "examples").mkdir()
    (tmp_path / "examples" / "hello.py").write_text("import sys; print('hi', sys.prefix)\n")
    out = rb.run_block(block("python examples/hello.py\n", "bash"), root=tmp_path)
    assert out.status == "ran", out.stderr
    assert out.stdout.split() == ["hi", sys.prefix]


def test_run_block_reports_a_failing_bash_line():
    out = rb.run_block(block("python -m pip install . && false\necho never\n", "bash"))
    assert out.status == "FAILED"
    assert out.why == "exit status 1, as: false"
    assert "never" not in out.stdout


def test_run_block_timeout_is_a_failure():
    out = rb.run_block(block("import time\ntime.sleep(30)\n"), timeout=0.5)
    assert out.status == "FAILED" and "timed out" in out.why


def test_main_exit_status_and_the_failing_block_stderr(tmp_path, capsys):
    readme = tmp_path / "README.md"
    readme.write_text(md("""
        ```python
        print("fine")
        ```

        <!-- ci: skip — not run -->
        ```python
        raise SystemExit(1)
        ```

        ```python
        raise RuntimeError("the README example broke")
        ```
        """))
    assert rb.main([str(readme)]) == 1
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith("README.md:1 ") and " ran " in out[0]
    assert out[1].startswith("README.md:6 ") and "skipped (ci: skip — not run)" in out[1]
    assert out[2].startswith("README.md:10 ") and "FAILED (exit status 1)" in out[2]
    assert any("RuntimeError: the README example broke" in line for line in out[3:])
    assert out[-1] == "README.md: 1 ran, 1 skipped, 1 failed (lines 10)"


def test_main_passes_when_every_block_runs_or_is_skipped(tmp_path, capsys):
    readme = tmp_path / "README.md"
    readme.write_text("```python\npass\n```\n<!-- needs: plot -->\n```python\n1 / 0\n```\n")
    assert rb.main([str(readme)]) == 0
    assert rb.main([str(readme), "--extras", "plot"]) == 1
    assert capsys.readouterr().out.splitlines()[-1].endswith("1 failed (lines 5)")


def test_main_malformed_readme_exits_2(tmp_path, capsys):
    readme = tmp_path / "README.md"
    readme.write_text("<!-- ci: sometimes -->\n```python\npass\n```\n")
    assert rb.main([str(readme)]) == 2
    assert "line 1" in capsys.readouterr().err
