"""benchmarks/machine.py: what a result file says about the CPU tells apart machines that share a name."""

from __future__ import annotations

import itertools
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "benchmarks"))
from machine import CpuShare, cpu_model  # noqa: E402

BLOCK = """processor\t: {n}
vendor_id\t: AuthenticAMD
cpu family\t: {family}
model\t\t: {model}
model name\t: AMD EPYC
flags\t\t: fpu sse2 {flags}

"""


def cpuinfo(tmp_path: Path, *blocks: str) -> Path:
    path = tmp_path / "cpuinfo"
    path.write_text("".join(blocks))
    return path


def test_two_epycs_with_the_same_name_are_told_apart(tmp_path):
    (tmp_path / "milan").mkdir()
    (tmp_path / "genoa").mkdir()
    milan = cpuinfo(tmp_path / "milan", BLOCK.format(n=0, family=25, model=1, flags="avx2 fma"))
    genoa = cpuinfo(tmp_path / "genoa", BLOCK.format(n=0, family=25, model=17, flags="avx2 avx512f avx512bw"))
    assert cpu_model(milan) == "AMD EPYC (family 25, model 1, AVX2)"
    assert cpu_model(genoa) == "AMD EPYC (family 25, model 17, AVX-512)"


def test_only_the_first_processor_is_read(tmp_path):
    path = cpuinfo(tmp_path, BLOCK.format(n=0, family=23, model=49, flags="avx2"),
                   BLOCK.format(n=1, family=99, model=99, flags="avx512f"))
    assert cpu_model(path) == "AMD EPYC (family 23, model 49, AVX2)"


def test_a_cpu_without_family_gives_its_name_and_a_missing_file_does_not_fail(tmp_path):
    arm = cpuinfo(tmp_path, "processor\t: 0\nmodel name\t: Neoverse-N1\nFeatures\t: fp asimd\n\n")
    assert cpu_model(arm) == "Neoverse-N1"
    assert isinstance(cpu_model(tmp_path / "missing"), str)


def test_cpu_share_is_the_cpu_seconds_over_the_wall_seconds(monkeypatch):
    import machine

    # 0.6 s of CPU in 1 s of wall time; after that the clocks stand still for anything else that reads them
    clocks = {"cpu": itertools.chain([10.0], itertools.repeat(10.6)),
              "wall": itertools.chain([100.0], itertools.repeat(101.0))}  # fmt: skip
    monkeypatch.setattr(machine.time, "process_time", lambda: next(clocks["cpu"]))
    monkeypatch.setattr(machine.time, "perf_counter", lambda: next(clocks["wall"]))
    with CpuShare() as used:
        pass
    assert used.share == 0.6  # beside other work: 60 % of its core


def test_cpu_share_of_waiting_is_near_zero():
    with CpuShare() as idle:
        time.sleep(0.2)
    assert idle.share < 0.5  # the wall clock runs, the CPU clock hardly does (however busy the machine)
