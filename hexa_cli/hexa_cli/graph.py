"""Node graphs: a YAML file naming nodes, their package/executable, name, namespace, parameters, remaps.

Schema (see hexa_sim/graphs/sim.yaml)::

    arguments: {name: default}           # optional; `hexa launch G name:=value`, used as $(arg name); or
                                         # name: {default: d, choices: [a, b]} (other values are refused)
    params_file: sim_params.yaml         # optional, --params-file format, relative to the graph file
    nodes:
      - package: hexa_sim
        executable: plant_node
        name: hexa_plant
        namespace: ""                    # optional
        parameters: {key: value}         # optional, override the params file (-p key:=value)
        remappings: {from: to}           # optional (-r from:=to)
        respawn: false                   # optional; respawn_delay: 1.0
        container: motor_pids            # optional: the nodes naming one container share one process (ros2
                                         # launch's ComposableNodeContainer); empty or absent: a process of its own
        if: $(arg panel)                 # optional, as in ros2 launch: the node runs only when true

A value that is wholly ``$(eval EXPR)`` is ros2 launch's Python expression: EXPR, after its ``$(arg ...)`` are
substituted, evaluated with no names but its literals (``$(eval "'$(arg ft)' == 'udp'")`` is true or false).

A graph is found by name in the ``graphs/`` folder of any hexa package (source checkout or colcon share).
"""
from __future__ import annotations

import dataclasses
import re
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path

import yaml

__all__ = ["NodeEntry", "Graph", "GraphError", "load_graph", "graph_arguments", "find_graph", "resolve_entry_point",
           "override", "dump_graph", "node_parameters", "PACKAGES"]

PACKAGES = ("hexa_sim", "hexa_kinematics", "hexa_control", "hexa_hw_bridge", "hexa_msgs_py", "hexa_description",
            "hexa_panel")


class GraphError(ValueError):
    """A graph file is missing or malformed, or names an unknown executable."""


@dataclass(frozen=True)
class NodeEntry:
    package: str
    executable: str
    name: str
    namespace: str = ""
    parameters: dict = field(default_factory=dict)
    remappings: dict = field(default_factory=dict)
    respawn: bool = False
    respawn_delay: float = 1.0
    container: str | None = None

    def ros_args(self, params_file: Path | None) -> list[str]:
        """The ``--ros-args`` that ``ros2 launch`` would give this node."""
        args = ["--ros-args", "-r", f"__node:={self.name}"]
        if self.namespace:
            args += ["-r", f"__ns:={self.namespace if self.namespace.startswith('/') else '/' + self.namespace}"]
        if params_file is not None:
            args += ["--params-file", str(params_file)]
        for key, value in self.parameters.items():
            text = yaml.safe_dump(value, default_flow_style=True).strip().removesuffix("...").strip()
            args += ["-p", f"{key}:={text}"]
        for src, dst in self.remappings.items():
            args += ["-r", f"{src}:={dst}"]
        return args


@dataclass(frozen=True)
class Graph:
    path: Path
    nodes: tuple[NodeEntry, ...]
    params_file: Path | None


def _graph_dirs() -> list[Path]:
    dirs = []
    for pkg in PACKAGES:
        src = Path(__file__).resolve().parent.parent.parent / pkg / "graphs"
        if src.is_dir():
            dirs.append(src)
            continue
        try:
            from ament_index_python.packages import PackageNotFoundError, get_package_share_directory
        except ImportError:
            continue
        try:
            share = Path(get_package_share_directory(pkg)) / "graphs"
        except (PackageNotFoundError, OSError):  # OSError: no AMENT_PREFIX_PATH (not a colcon install)
            continue
        if share.is_dir():
            dirs.append(share)
    return dirs


def find_graph(name: str) -> Path:
    """A graph file by path, or by name (``sim`` -> <pkg>/graphs/sim.yaml)."""
    path = Path(name)
    if path.suffix in (".yaml", ".yml") and path.is_file():
        return path
    for d in _graph_dirs():
        if (d / f"{name}.yaml").is_file():
            return d / f"{name}.yaml"
    known = sorted(p.stem for d in _graph_dirs() for p in d.glob("*.yaml") if not p.stem.endswith("_params"))
    raise GraphError(f"no graph {name!r}; known graphs: {known}")


def _substitute(value, args: dict[str, str]):
    if isinstance(value, str):
        def repl(m):
            if m.group(1) not in args:
                raise GraphError(f"$(arg {m.group(1)}) is not an argument of the graph ({sorted(args)})")
            return str(args[m.group(1)])
        whole = re.fullmatch(r"\$\(arg (\w+)\)", value)
        if whole:  # keep the argument's YAML type (a number stays a number)
            return yaml.safe_load(str(repl(whole)))
        text = re.sub(r"\$\(arg (\w+)\)", repl, value)
        expression = re.fullmatch(r"\$\(eval (.+)\)", text, re.DOTALL)
        return _evaluate(expression.group(1).strip(), value) if expression else text
    if isinstance(value, dict):
        return {k: _substitute(v, args) for k, v in value.items()}
    if isinstance(value, list):
        return [_substitute(v, args) for v in value]
    return value


def _evaluate(expression: str, source: str):
    """``$(eval EXPR)``: EXPR (in double quotes, as ros2 launch writes it, or bare) evaluated without names or
    builtins.
    """
    if len(expression) >= 2 and expression[0] == expression[-1] == '"':
        expression = expression[1:-1]
    try:
        return eval(expression, {"__builtins__": {}}, {})   # noqa: S307 - the graph file's own expression, no names
    except Exception as exc:  # noqa: BLE001 - any error of the expression is the graph file's
        raise GraphError(f"{source}: cannot evaluate {expression!r}: {exc}") from exc


def _read(path: Path) -> dict:
    try:
        return yaml.safe_load(path.read_text()) or {}
    except yaml.YAMLError as exc:
        raise GraphError(f"{path}: not valid YAML: {exc}") from exc


def _declared(doc: dict) -> tuple[dict, dict]:
    """({argument: default}, {argument: choices}) of a graph file's ``arguments``."""
    defaults, choices = {}, {}
    for key, value in (doc.get("arguments") or {}).items():
        if isinstance(value, dict):
            defaults[key] = value.get("default")
            if "choices" in value:
                choices[key] = [str(c) for c in value["choices"]]
        else:
            defaults[key] = value
    return defaults, choices


def graph_arguments(name: str) -> dict[str, str]:
    """The arguments graph ``name`` declares, with their defaults as text (what its launch file declares)."""
    args, _ = _declared(_read(find_graph(name)))
    return {key: str(value).lower() if isinstance(value, bool) else str(value) for key, value in args.items()}


def load_graph(name: str, overrides: dict[str, str] | None = None) -> Graph:
    """Read a graph, with ``overrides`` for its arguments (an unknown argument is an error)."""
    path = find_graph(name)
    doc = _read(path)
    args, choices = _declared(doc)
    unknown = sorted(set(overrides or {}) - set(args))
    if unknown:
        raise GraphError(f"{path.name}: unknown arguments {unknown}; the graph takes {sorted(args)}")
    args.update(overrides or {})
    for key, allowed in choices.items():
        if str(args[key]) not in allowed:
            raise GraphError(f"{path.name}: {key}:={args[key]} is not one of {allowed}")
    doc = _substitute({k: v for k, v in doc.items() if k != "arguments"}, args)
    nodes = []
    for k, item in enumerate(doc.get("nodes") or []):
        item = dict(item)
        condition = item.pop("if", True)
        if not isinstance(condition, bool):
            raise GraphError(f"{path.name}: nodes[{k}]: 'if' must be true or false, got {condition!r}")
        if not condition:
            continue
        item["container"] = item.get("container") or None   # ($(arg ...) of an empty argument reads as None)
        try:
            entry = NodeEntry(**item)
        except TypeError as exc:
            raise GraphError(f"{path.name}: nodes[{k}]: {exc}") from exc
        if entry.container is not None and (not isinstance(entry.container, str) or entry.respawn):
            raise GraphError(f"{path.name}: nodes[{k}] ({entry.name}): container must be a name, and a node in a "
                             f"container cannot respawn alone; got container {entry.container!r}, respawn "
                             f"{entry.respawn}")
        resolve_entry_point(entry.package, entry.executable)
        nodes.append(entry)
    if not nodes:
        raise GraphError(f"{path.name}: no nodes")
    names = [f"{n.namespace}/{n.name}" for n in nodes]
    if len(set(names)) != len(names):
        raise GraphError(f"{path.name}: node names must be unique, got {names}")
    clashes = sorted({n.container for n in nodes} & {n.name for n in nodes})
    if clashes:   # (the launcher labels a process by its node's or its container's name)
        raise GraphError(f"{path.name}: a container cannot have a node's name, got {clashes}")
    params = doc.get("params_file")
    params_path = (path.parent / params) if params else None
    if params_path is not None and not params_path.is_file():
        raise GraphError(f"{path.name}: params_file {params_path} does not exist")
    return Graph(path=path, nodes=tuple(nodes), params_file=params_path)


def resolve_entry_point(package: str, executable: str) -> metadata.EntryPoint:
    """The console-script entry point ``executable`` of distribution ``package`` (what ``ros2 run`` runs)."""
    try:
        dist = metadata.distribution(package)
    except metadata.PackageNotFoundError as exc:
        raise GraphError(f"package {package!r} is not installed") from exc
    for ep in dist.entry_points:
        if ep.group == "console_scripts" and ep.name == executable:
            return ep
    have = sorted(ep.name for ep in dist.entry_points if ep.group == "console_scripts")
    raise GraphError(f"package {package!r} has no executable {executable!r}; it has {have}")


def override(graph: Graph, directory: Path, parameters: dict[str, dict], drop: tuple[str, ...] = ()) -> Graph:
    """A copy of ``graph`` whose params file (written into ``directory``) has ``parameters`` ({node: {name:
    value}}) on top of the graph's own, without the nodes named in ``drop``.
    """
    params = yaml.safe_load(graph.params_file.read_text()) if graph.params_file else {}
    for node, values in parameters.items():
        params.setdefault(node, {"ros__parameters": {}})["ros__parameters"].update(values)
    path = Path(directory) / f"{graph.path.stem}_params.yaml"
    path.write_text(yaml.safe_dump(params))
    return dataclasses.replace(graph, params_file=path, nodes=tuple(n for n in graph.nodes if n.name not in drop))


def node_parameters(graph: Graph, name: str) -> dict:
    """The parameters node ``name`` of ``graph`` starts with: its params file entry, then the graph's own
    (``-p``, which take precedence), as the node would declare them.
    """
    entry = next((n for n in graph.nodes if n.name == name), None)
    if entry is None:
        raise GraphError(f"{graph.path.name}: no node {name!r}; it has {[n.name for n in graph.nodes]}")
    params = yaml.safe_load(graph.params_file.read_text()) if graph.params_file else {}
    return dict((params or {}).get(name, {}).get("ros__parameters", {})) | dict(entry.parameters)


def dump_graph(graph: Graph, path: Path) -> Path:
    """Write ``graph`` (arguments already substituted) as a graph file that :func:`load_graph` reads back."""
    doc = {"nodes": [dataclasses.asdict(n) for n in graph.nodes]}
    if graph.params_file is not None:
        doc["params_file"] = str(Path(graph.params_file).resolve())
    Path(path).write_text(yaml.safe_dump(doc, sort_keys=False))
    return Path(path)
