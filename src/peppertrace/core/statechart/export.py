"""Diagrams generated from a statechart's YAML: Mermaid text and a graphviz SVG.

Both come from the checked Chart, never drawn by hand. The SVG carries the sha256 of the DOT
source it was rendered from, so `check` compares what the YAML gives now with what is
committed without depending on the local graphviz version's exact SVG output.
"""
import hashlib
import re
import shutil
import subprocess
from pathlib import Path

from .loader import SEPARATOR

SOURCE_MARK = "peppertrace-dot-sha256"


def _edge_label(t):
    parts = [t.trigger]
    if t.conditions:
        parts.append("[" + " and ".join(t.conditions) + "]")
    if t.unless:
        parts.append("[not " + " or not ".join(t.unless) + "]")
    return " ".join(parts)


def _edges(transitions):
    """(source, dest, labels) with the labels of parallel edges merged, in chart order."""
    merged = {}
    for t in transitions:
        for s in t.sources:
            merged.setdefault((s, t.dest), []).append(_edge_label(t))
    return [(s, d, labels) for (s, d), labels in merged.items()]


def _initial_of(state):
    return state.get("initial")


def to_mermaid(chart):
    """A Mermaid stateDiagram-v2 (nested states, `--` between parallel regions)."""
    lines = ["stateDiagram-v2", f"    %% generated from {chart.path.name}: do not edit"]
    ids = {name: name for name in chart.state_names}

    def emit(states, prefix, indent, parallel=False):
        pad = "    " * indent
        for i, state in enumerate(states):
            full = SEPARATOR.join(prefix + [state["name"]])
            kids = state.get("parallel") or state.get("children")
            if parallel and i:
                lines.append(f"{pad}--")
            if kids:
                lines.append(f"{pad}state \"{state['name']}\" as {ids[full]} {{")
                if _initial_of(state):
                    lines.append(f"{pad}    [*] --> {ids[full + SEPARATOR + state['initial']]}")
                emit(kids, prefix + [state["name"]], indent + 1, parallel="parallel" in state)
                for s, d, labels in _edges(chart.transitions):
                    if d and s.rsplit(SEPARATOR, 1)[0] == full and d.rsplit(SEPARATOR, 1)[0] == full:
                        lines.append(f"{pad}    {ids[s]} --> {ids[d]}: {', '.join(labels)}")
                lines.append(f"{pad}}}")
            else:
                lines.append(f"{pad}state \"{state['name']}\" as {ids[full]}")

    lines.append(f"    [*] --> {chart.initial}")
    emit(chart.states, [], 1)
    for s, d, labels in _edges(chart.transitions):
        if d is None:
            lines.append(f"    note right of {ids[s]}: internal: {', '.join(labels)}")
        elif s.rsplit(SEPARATOR, 1)[0] != d.rsplit(SEPARATOR, 1)[0]:
            lines.append(f"    {ids[s]} --> {ids[d]}: {', '.join(labels)}")
    return "\n".join(lines) + "\n"


def to_dot(chart):
    """Graphviz DOT: clusters for compound states, dashed clusters for parallel regions."""
    out = ["digraph statechart {",
           f'  // generated from {chart.path.name}: do not edit',
           '  graph [compound=true, rankdir=LR, fontname="Helvetica", fontsize=12, nodesep=0.3];',
           '  node [shape=box, style="rounded,filled", fillcolor="#eef3fb", fontname="Helvetica", fontsize=11];',
           '  edge [fontname="Helvetica", fontsize=9, color="#444444"];']
    compound = set()

    def node_id(full):
        return re.sub(r"\W", "_", full)

    def anchor(full):
        # Edges to a compound state land on its initial child (graphviz has no cluster nodes).
        return node_id(full + "__anchor") if full in compound else node_id(full)

    def emit(states, prefix, indent, in_parallel=False):
        pad = "  " * indent
        for state in states:
            full = SEPARATOR.join(prefix + [state["name"]])
            kids = state.get("parallel") or state.get("children")
            if kids:
                compound.add(full)
                style = "dashed" if in_parallel else "rounded"
                out.append(f"{pad}subgraph cluster_{node_id(full)} {{")
                out.append(f'{pad}  label="{state["name"]}"; style="{style}"; color="#7a8aa6";')
                entry = []
                for key in ("on_enter", "on_exit"):
                    if state.get(key):
                        entry.append(f"{key.replace('on_', '')}/ {state[key]}")
                out.append(f'{pad}  {node_id(full + "__anchor")} [shape=point, width=0.08, '
                           f'label="", xlabel="{(chr(92) + "n").join(entry)}", fontsize=8];')
                if state.get("initial"):
                    out.append(f"{pad}  {node_id(full + '__anchor')} -> "
                               f"{anchor(full + SEPARATOR + state['initial'])} [style=dotted];")
                emit(kids, prefix + [state["name"]], indent + 1, in_parallel="parallel" in state)
                out.append(f"{pad}}}")
            else:
                label = state["name"]
                cbs = [f"{k.replace('on_', '')}/ {state[k]}" for k in ("on_enter", "on_exit")
                       if state.get(k)]
                # A state without callbacks is just its name (an empty <font> is no DOT).
                extra = (f'<br/><font point-size="8">{"<br/>".join(cbs)}</font>' if cbs
                         else "")
                out.append(f'{pad}{node_id(full)} [label=<<b>{label}</b>{extra}>];')

    emit(chart.states, [], 1)
    for s, d, labels in _edges(chart.transitions):
        text = "\\n".join(labels)
        if d is None:
            out.append(f'  {anchor(s)} -> {anchor(s)} [label="{text}\\n(internal)", '
                       f'style=dashed, color="#999999"];')
        else:
            out.append(f'  {anchor(s)} -> {anchor(d)} [label="{text}"];')
    out.append("}")
    return "\n".join(out) + "\n"


def dot_hash(dot):
    return hashlib.sha256(dot.encode()).hexdigest()


def render_svg(dot):
    """SVG from DOT through graphviz's `dot`, with the DOT's hash embedded."""
    exe = shutil.which("dot")
    if exe is None:
        raise RuntimeError("graphviz 'dot' not found: apt-get install graphviz (make setup does)")
    svg = subprocess.run([exe, "-Tsvg"], input=dot.encode(), capture_output=True, check=True).stdout
    svg = svg.decode()
    return svg.replace("<svg ", f"<!-- {SOURCE_MARK}: {dot_hash(dot)} -->\n<svg ", 1)


def outputs(chart):
    """{filename: text} for one chart: <name>.mmd and <name>.svg."""
    dot = to_dot(chart)
    return {f"{chart.name}.mmd": to_mermaid(chart), f"{chart.name}.svg": dot}


def export(chart, out_dir):
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for name, text in outputs(chart).items():
        if name.endswith(".svg"):
            text = render_svg(text)
        (out_dir / name).write_text(text, encoding="utf-8")
        written.append(out_dir / name)
    return written


def stale(chart, out_dir):
    """Names of committed diagrams that differ from what the YAML gives now."""
    out_dir = Path(out_dir)
    problems = []
    for name, text in outputs(chart).items():
        path = out_dir / name
        if not path.exists():
            problems.append(f"{path} is missing")
            continue
        current = path.read_text(encoding="utf-8")
        if name.endswith(".svg"):
            m = re.search(SOURCE_MARK + r": ([0-9a-f]{64})", current)
            if not m or m.group(1) != dot_hash(text):
                problems.append(f"{path} was not generated from the current {chart.path.name}")
        elif current != text:
            problems.append(f"{path} differs from what {chart.path.name} gives now")
    return problems
