"""The package's layout: the learner's path at the top imports nothing from the folders, and no module
imports itself round a circle; ``ddpg_tf``'s names load their own modules only."""

from __future__ import annotations

import ast
import json
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "ddpg_tf"
FOLDERS = ("algorithms", "analysis", "course", "envs", "experiments", "fast")


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def modules() -> dict[str, Path]:
    return {module_name(path): path for path in sorted(PACKAGE.rglob("*.py"))}


def imports_of(path: Path, known: set[str]) -> set[str]:
    """Every ddpg_tf module ``path`` imports, at the top or inside a function (``from a import b``: a.b if a module).

    Imports under ``if TYPE_CHECKING:`` are left out: they never run.
    """
    found: set[str] = set()
    for node in runtime_nodes(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found |= {alias.name for alias in node.names if alias.name in known}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0 and node.module in known:
            submodules = {f"{node.module}.{alias.name}" for alias in node.names} & known
            found |= submodules or {node.module}
            if len(submodules) < len(node.names):  # names from the module itself too
                found.add(node.module)
    return found - {module_name(path)}


def runtime_nodes(tree: ast.AST) -> list[ast.AST]:
    nodes, queue = [], [tree]
    while queue:
        node = queue.pop()
        if isinstance(node, ast.If) and isinstance(node.test, ast.Name) and node.test.id == "TYPE_CHECKING":
            queue.extend(node.orelse)
            continue
        nodes.append(node)
        queue.extend(ast.iter_child_nodes(node))
    return nodes


def graph() -> dict[str, set[str]]:
    known = set(modules())
    return {name: imports_of(path, known) for name, path in modules().items()}


def core_modules() -> list[str]:
    return [name for name in modules() if name.count(".") == 1 and name.split(".")[1] not in FOLDERS
            and name != "ddpg_tf.__main__"]  # fmt: skip


def test_the_core_imports_nothing_from_the_folders():
    edges = graph()
    assert "ddpg_tf.agent" in core_modules() and "ddpg_tf.training" in core_modules()
    upward = {(name, target) for name in core_modules() for target in edges[name]
              if target.split(".")[1] in FOLDERS}  # fmt: skip
    assert not upward, f"core modules import from the folders above them: {sorted(upward)}"


def test_no_module_imports_itself_round_a_circle():
    edges, circles, state = graph(), [], {}

    def visit(name: str, path: list[str]) -> None:
        state[name] = "open"
        for target in sorted(edges[name]):
            if state.get(target) == "open":
                circles.append(path[path.index(target):] + [target])
            elif target not in state:
                visit(target, path + [target])
        state[name] = "done"

    for name in sorted(edges):
        if name not in state:
            visit(name, [name])
    assert not circles, f"import circles: {circles}"


def test_the_graph_sees_function_level_imports():
    # the reader above must catch the kind of import the old circles used (inside a function)
    edges = graph()
    assert "ddpg_tf.fast" in edges["ddpg_tf.algorithms.factory"]
    assert "ddpg_tf.training" in edges["ddpg_tf.analysis.evaluation"]


def loaded_after(*statements: str, then: str = "") -> tuple[list[list[str]], str]:
    """The package's modules loaded after each statement in turn, in one fresh interpreter, and what ``then``
    (run after them) printed."""
    listing = "print(json.dumps(sorted(m for m in sys.modules if m.startswith('ddpg_tf'))))"
    code = "import sys, json\n" + "".join(f"{statement}\n{listing}\n" for statement in statements)
    code += "print('--- then')\n" + then
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    listings, printed = done.stdout.split("--- then\n")
    return [json.loads(line) for line in listings.strip().splitlines()[-len(statements):]], printed


def test_one_name_loads_its_own_module_and_the_core_no_folder_nor_a_saved_td3_agent(tmp_path):
    """One fresh interpreter (each imports TensorFlow): ``from ddpg_tf import ReplayBuffer`` loads the buffer's
    module and not the agent's; ``import ddpg_tf.agent`` then loads no folder's module, and there loading a saved
    TD3 agent, whose class lives in a folder, says which import it needs rather than building another agent.
    (The last was a fresh interpreter of tests/test_agent_changes.py's; the parent saves the agent.)"""
    from tests.helpers import agent_with_transitions

    agent_with_transitions(twin_critics=True, target_policy_noise=0.2, policy_delay=2).save(tmp_path / "td3")
    load = (f"from ddpg_tf.agent import DDPGAgent\ntry:\n    DDPGAgent.load({str(tmp_path / 'td3')!r})\n"
            "except ValueError as error:\n    print(error)")  # fmt: skip
    (one_name, agent), printed = loaded_after("from ddpg_tf import ReplayBuffer", "import ddpg_tf.agent", then=load)
    assert "ddpg_tf.replay_buffer" in one_name
    assert "ddpg_tf.agent" not in one_name and "ddpg_tf.training" not in one_name, one_name
    assert "ddpg_tf.agent" in agent
    assert not [name for name in agent if name.count(".") >= 1 and name.split(".")[1] in FOLDERS], agent
    assert "import TD3Agent first" in printed and "load_any_agent" in printed, printed


@pytest.mark.parametrize("name", sorted(__import__("ddpg_tf").__all__))
def test_every_public_name_resolves_to_its_home(name):
    import ddpg_tf

    value = getattr(ddpg_tf, name)
    assert value.__module__.startswith("ddpg_tf."), (name, value.__module__)


def test_an_unknown_name_is_an_attribute_error():
    import ddpg_tf

    with pytest.raises(AttributeError, match="no attribute 'DDPGAgnet'"):
        ddpg_tf.DDPGAgnet  # noqa: B018
