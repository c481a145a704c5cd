"""What the benchmarks record about the machine they ran on (standard library only)."""

from __future__ import annotations

import platform
import time
from pathlib import Path
from typing import Any


def cpu_model(cpuinfo: Path = Path("/proc/cpuinfo")) -> str:
    """The CPU's model name, family, model and widest vector unit, as ``/proc/cpuinfo`` gives them.

    The same seed gives the same digits only on the same CPU and library versions. Virtual
    machines often report a bare "AMD EPYC"; the family, the model and AVX-512's presence
    tell such machines apart where the name does not.
    """
    try:
        lines = cpuinfo.read_text().splitlines()
    except OSError:
        return platform.processor() or "unknown"
    fields: dict[str, str] = {}
    for line in lines:
        if not line.strip():
            break  # the first processor's block is enough
        key, _, value = line.partition(":")
        fields.setdefault(key.strip(), value.strip())
    name = fields.get("model name", "unknown")
    flags = fields.get("flags", "").split()
    vector = "AVX-512" if "avx512f" in flags else "AVX2" if "avx2" in flags else "no AVX2"
    if "cpu family" not in fields:
        return name
    return f"{name} (family {fields['cpu family']}, model {fields.get('model', '?')}, {vector})"


class CpuShare:
    """The share of its core a run had: the process's CPU seconds over the wall seconds it took.

    A run pinned to one core with the core to itself comes close to 1; beside other work on the
    same core it gets less, and its wall time then measures the machine's load as much as the
    code. Recorded with every timed result so that a table can say which times were contended.
    """

    def __enter__(self) -> CpuShare:
        self.share = float("nan")
        self._cpu, self._wall = time.process_time(), time.perf_counter()
        return self

    def __exit__(self, *exc: Any) -> None:
        wall = time.perf_counter() - self._wall
        self.share = round((time.process_time() - self._cpu) / wall, 3) if wall > 0 else float("nan")
