"""Every C block of the docs (README.md, docs/*.md) compiles as written against the
checked-in header and runs against the library under test (the Linux x86-64 library
the FMUs hold, found through the rpath as the docs' build line does)."""

import json
import re
import subprocess

import pytest

from conftest import CLI, LIBRARY, ROOT

DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
BLOCKS = [(doc.name, k, block) for doc in DOCS for k, block in enumerate(re.findall(r"```c\n(.*?)```", doc.read_text(), re.S))]


def test_the_docs_have_c_blocks():
    assert BLOCKS, "no ```c block found in the docs"


@pytest.mark.parametrize("doc,index,source", BLOCKS, ids=[f"{d}-{k}" for d, k, _ in BLOCKS])
def test_c_block_compiles_and_runs(tmp_path, doc, index, source):
    program = tmp_path / "prog"
    (tmp_path / "prog.c").write_text(source)
    library = LIBRARY.parent
    subprocess.run(
        ["cc", "-std=c99", "-Wall", "-Werror", "-o", str(program), str(tmp_path / "prog.c"), f"-I{ROOT / 'fmu/include'}",
         f"-L{library}", f"-Wl,-rpath,{library}", "-l:" + LIBRARY.name, "-lm"],
        check=True,
    )
    run = subprocess.run([str(program)], capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    found = re.fullmatch(r"T1 = ([0-9.]+) N, Omega_d = ([0-9.]+)\n", run.stdout)
    assert found, run.stdout
    # The same pose through the CLI with the same robot.
    robot = tmp_path / "robot.json"
    robot.write_text('{"end_effector_mass": 60}')
    cli = subprocess.run(
        [str(CLI), "pose", "--x", "28.5", "--y", "20", "--z", "10", "--vy", "6.283185", "--ax", "-3.947842",
         "--az", "-0.2", "--config", str(robot), "--json"],
        check=True, capture_output=True, text=True,
    )
    t1 = json.loads(cli.stdout)["distribution"]["cables"][0]["tension_effector"]
    assert float(found[1]) == pytest.approx(t1, abs=0.05)
